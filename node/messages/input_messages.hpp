#pragma once
#include <optional>
#include <string>

#include "hopnav/pipeline/pipeline_inputs.hpp"
#include "mavros_msgs/msg/Altitude.h"
#include "sensor_msgs/msg/Image.h"
#include "sensor_msgs/msg/Imu.h"

namespace hopnav::messages {

// A decoded input, or the reason it was dropped (counted by the node).
template <typename T>
struct Decoded {
  std::optional<T> value;
  std::string reason;  // set when value is empty
};

// sensor_msgs/Image in mono8, rgb8, bgr8, rgba8, bgra8 or mono16 to 8-bit
// grey. Dropped: unknown encoding, zero size, step smaller than a row,
// data not step x height bytes.
Decoded<ImageInput> decode_image(const sensor_msgs::msg::Image& msg);

// How the IMU orientation is expressed: "enu_flu" (ROS REP 103, what MAVROS
// publishes) or "ned_frd" (PX4/aerospace).
enum class ImuFrame { enu_flu, ned_frd };
ImuFrame imu_frame_from_string(const std::string& name);

// sensor_msgs/Imu: orientation = attitude, angular_velocity = body rates.
// Dropped: NaN/inf, a quaternion far from unit norm, orientation marked
// unknown (covariance[0] = -1, the ROS convention).
Decoded<AttitudeInput> decode_imu(const sensor_msgs::msg::Imu& msg, ImuFrame frame);

// mavros_msgs/Altitude: the field used as height above ground is configurable
// (monotonic, amsl, local, relative, terrain, bottom_clearance). Dropped: NaN.
Decoded<AltitudeInput> decode_altitude(const mavros_msgs::msg::Altitude& msg, const std::string& field);
bool is_altitude_field(const std::string& field);

}  // namespace hopnav::messages
