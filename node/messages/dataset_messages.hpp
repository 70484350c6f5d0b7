#pragma once
#include <opencv2/core.hpp>
#include <string>

#include "hopnav/sim/dataset.hpp"
#include "mavros_msgs/msg/Altitude.h"
#include "messages/input_messages.hpp"
#include "sensor_msgs/msg/Image.h"
#include "sensor_msgs/msg/Imu.h"
#include "sensor_msgs/msg/NavSatFix.h"

namespace hopnav::messages {

// A dataset's records as the ROS messages a vehicle would publish (the
// inverse of input_messages). Attitude goes out in `frame` (ROS: enu_flu),
// altitude in every height field (amsl and terrain unknown: NaN), the
// ground truth as a GPS fix with its 1-sigma in the covariance.
sensor_msgs::msg::Image to_image_message(std::int64_t t_ns, const cv::Mat& image, const std::string& frame_id);
sensor_msgs::msg::Imu to_imu_message(const ImuSample& s, ImuFrame frame);
mavros_msgs::msg::Altitude to_altitude_message(const AltitudeSample& s);
sensor_msgs::msg::NavSatFix to_gps_message(const GroundTruthRecord& g, double sigma_m);

}  // namespace hopnav::messages
