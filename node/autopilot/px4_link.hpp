#pragma once
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "autopilot/px4_options.hpp"
#include "dds/dds_participant.hpp"
#include "dds/px4_endpoints.hpp"
#include "messages/input_messages.hpp"
#include "hopnav/pipeline/pipeline_inputs.hpp"
#include "hopnav/localizer/localizer.hpp"

namespace hopnav {

// The node's side of PX4's uXRCE-DDS agent: attitude (vehicle_attitude with
// the last sensor_combined gyro) and height (vehicle_local_position) in,
// every registered fix out to aux_global_position for EKF2, with PX4's QoS.
class Px4Link {
 public:
  using Push = std::function<void(PipelineInput)>;
  using Drop = std::function<void(const std::string& reason)>;
  Px4Link(dds::Participant& participant, const AutopilotOptions& options, Push push, Drop drop);
  Px4Link(const Px4Link&) = delete;
  Px4Link& operator=(const Px4Link&) = delete;

  // Sends the estimate when it is a fix (messages/px4_messages.hpp); from
  // the pipeline's thread.
  void publish(const Estimate& e);
  // No more input (the readers go), while the fixes of the queued frames
  // still go out.
  void close_inputs();
  const Px4Topics& topics() const { return topics_; }

 private:
  void take_height(const messages::Decoded<AltitudeInput>& d);
  AutopilotOptions options_;
  Px4Topics topics_;
  Push push_;
  Drop drop_;
  std::mutex gyro_mutex_;
  Eigen::Vector3d gyro_ = Eigen::Vector3d::Zero();  // the last sensor_combined rates

  // Writers before readers: the readers' callbacks go first when destroyed.
  // One of the three, by version.
  std::unique_ptr<dds::Px4GlobalPositionWriter> global_writer_;
  std::unique_ptr<dds::Px4GlobalPosition115Writer> global_1_15_writer_;
  std::unique_ptr<dds::Px4AuxGlobalPositionWriter> aux_writer_;
  std::unique_ptr<dds::Px4SensorReader> sensor_reader_;
  std::unique_ptr<dds::Px4AttitudeReader> attitude_reader_;
  // One of the two, by version.
  std::unique_ptr<dds::Px4LocalPositionReader> local_position_reader_;
  std::unique_ptr<dds::Px4LocalPosition115Reader> local_position_1_15_reader_;
};

}  // namespace hopnav
