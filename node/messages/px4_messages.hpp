#pragma once
// PX4's uORB messages over DDS (idl/px4_msgs) to the pipeline's inputs, and
// a fix to the message EKF2 fuses as an auxiliary global position.
#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "hopnav/pipeline/localizer_pipeline.hpp"
#include "messages/input_messages.hpp"
#include "px4_msgs/msg/AuxGlobalPosition.h"
#include "px4_msgs/msg/SensorCombined.h"
#include "px4_msgs/msg/VehicleAttitude.h"
#include "px4_msgs/msg/VehicleGlobalPosition.h"
#include "px4_msgs/msg/VehicleLocalPosition.h"
#include "px4_msgs_1_15/msg/VehicleGlobalPosition.h"
#include "px4_msgs_1_15/msg/VehicleLocalPosition.h"

namespace hopnav::messages {

constexpr std::int64_t kNanosPerMicro = 1000;

// PX4 stamps are microseconds of its clock (the agent's, after its time
// synchronisation): the sample's own time where the message has one, in ns;
// none when it does not fit (over 292 years: a corrupt stamp).
std::optional<std::int64_t> px4_sample_ns(std::uint64_t timestamp_sample_us, std::uint64_t timestamp_us);

// The gyro's body rates (FRD, rad/s). Dropped: NaN.
Decoded<Eigen::Vector3d> decode_px4_gyro(const px4_msgs::msg::SensorCombined& msg);
// The attitude (FRD body into NED, as the localiser takes it) with the last
// gyro rates. Dropped: NaN, a quaternion far from unit norm.
Decoded<AttitudeInput> decode_px4_attitude(const px4_msgs::msg::VehicleAttitude& msg, const Eigen::Vector3d& body_rates);
// All three drop a stamp that does not fit in ns: "px4_stamp_out_of_range".
// Height above the ground: dist_bottom while EKF2 holds it valid (a range
// finder or its terrain estimate: the ground under the vehicle, what the
// rectification needs), else -z, the height above EKF2's origin (the
// take-off point: right over flat ground). Dropped: neither valid, or not
// above the ground.
Decoded<AltitudeInput> decode_px4_height(const px4_msgs::msg::VehicleLocalPosition& msg);
Decoded<AltitudeInput> decode_px4_height(const px4_msgs_1_15::msg::VehicleLocalPosition& msg);  // PX4 1.15

// A fix as PX4 1.16-1.17's VehicleGlobalPosition, 1.15's and 1.18's
// AuxGlobalPosition: timestamp 0 (PX4 stamps it on arrival), timestamp_sample
// the frame's capture time, eph the horizontal 1-sigma, no altitude.
px4_msgs::msg::VehicleGlobalPosition to_px4_global_position(const Estimate& e);
px4_msgs_1_15::msg::VehicleGlobalPosition to_px4_1_15_global_position(const Estimate& e);
px4_msgs::msg::AuxGlobalPosition to_px4_aux_global_position(const Estimate& e, int source_id);
// Whether a frame's estimate goes to the autopilot: registered fixes only
// (a position carried by the flow is the autopilot's own IMU over again).
bool is_px4_fix(const Estimate& e);

}  // namespace hopnav::messages
