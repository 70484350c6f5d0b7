#pragma once
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "autopilot/px4_link.hpp"
#include "dds/dds_participant.hpp"
#include "dds/ros_endpoints.hpp"
#include "hopnav/geo/map.hpp"
#include "hopnav/localizer/localizer.hpp"
#include "hopnav/pipeline/localizer_pipeline.hpp"
#include "hopnav/telemetry/flight_log.hpp"
#include "hopnav/telemetry/flight_record.hpp"
#include "messages/input_messages.hpp"
#include "node_config.hpp"

namespace hopnav {

// The last geo-pose heard from one vehicle (own or another).
struct VehiclePose {
  std::string vehicle_namespace;
  std::int64_t t_ns = 0;
  double lat = 0.0, lon = 0.0, sigma_m = 0.0;
  std::uint64_t poses = 0;
};

// The product: one DDS participant around the localiser pipeline.
// Inputs (image, IMU, altitude, optional GPS; with node.autopilot px4 the
// attitude and height come from PX4's topics and fixes also go to PX4) are
// decoded on Fast DDS's
// receive threads (bad samples dropped and counted by reason) and queued; the
// localiser runs on the pipeline's thread and every frame's result goes out
// as a status, and, when it carries a position, as a geo-pose and a fix.
class NavigationNode {
 public:
  NavigationNode(const NodeConfig& config, const Map& map);
  ~NavigationNode();
  NavigationNode(const NavigationNode&) = delete;
  NavigationNode& operator=(const NavigationNode&) = delete;

  void start();
  void stop();  // finishes the queued input, then returns

  // Input dropped before the localiser, by reason: bad samples the decoders
  // refused and samples Fast CDR could not parse (malformed on the wire).
  std::map<std::string, std::uint64_t> dropped_input() const;
  const FlightRecord& record() const { return record_; }
  // This flight's log on disk, or null when the log is off.
  const FlightLog* flight_log() const { return flight_log_.get(); }
  const NodeConfig& config() const { return config_; }
  PipelineCounters counters() const { return pipeline_->counters(); }
  std::map<std::string, VehiclePose> vehicles() const;

 private:
  void drop(const std::string& reason);
  void publish(const PipelineOutput& out);
  void heard_pose(const std::string& ns, const geographic_msgs::msg::GeoPoseWithCovarianceStamped& m);
  void heard_gps(const sensor_msgs::msg::NavSatFix& m);
  // Distance from the GPS fix nearest in time to t_ns (NaN: none close enough).
  double gps_distance(std::int64_t t_ns, const LatLon& position) const;


  NodeConfig config_;
  messages::ImuFrame imu_frame_;
  Localizer localizer_;
  std::unique_ptr<LocalizerPipeline> pipeline_;

  FlightRecord record_;
  std::unique_ptr<FlightLog> flight_log_;
  mutable std::mutex mutex_;
  std::map<std::string, VehiclePose> vehicles_;

  // Declared last: destroyed first, so no callback outlives what it uses.
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::GeoPoseWriter> geopose_writer_;
  std::unique_ptr<dds::FixWriter> fix_writer_;
  std::unique_ptr<dds::StatusWriter> status_writer_;
  std::unique_ptr<dds::ImageReader> image_reader_;
  std::unique_ptr<dds::ImuReader> imu_reader_;
  std::unique_ptr<dds::AltitudeReader> altitude_reader_;
  std::unique_ptr<dds::FixReader> gps_reader_;
  std::vector<std::unique_ptr<dds::GeoPoseReader>> fleet_readers_;
  std::unique_ptr<Px4Link> px4_;  // node.autopilot px4: instead of the IMU and altitude readers
};

}  // namespace hopnav
