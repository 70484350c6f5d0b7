#pragma once
#include <cstdint>
#include <map>
#include <string>

#include "geographic_msgs/msg/GeoPoseWithCovarianceStamped.h"
#include "hopnav/pipeline/localizer_pipeline.hpp"
#include "hopnav_msgs/msg/RegistrationStatus.h"
#include "sensor_msgs/msg/NavSatFix.h"

namespace hopnav::messages {

// Variance for what the node does not measure (altitude above the ellipsoid,
// orientation: it only relays the IMU's): large, as ROS consumers expect.
constexpr double kUnknownVariance = 1e6;
constexpr const char* kEarthFrame = "wgs84";

// The estimate of one frame as ROS messages (stamp = the frame's stamp).
// Position with covariance sigma^2 on east and north (ENU, m^2); altitude is
// NaN (unknown), orientation the IMU's attitude converted to ENU/FLU.
geographic_msgs::msg::GeoPoseWithCovarianceStamped to_geopose(const PipelineOutput& out);
sensor_msgs::msg::NavSatFix to_navsatfix(const PipelineOutput& out);

// What the localiser did with the frame, with every count so far; input the
// node dropped before the localiser is merged in under its own reasons.
hopnav_msgs::msg::RegistrationStatus to_status(const PipelineOutput& out,
                                               const std::map<std::string, std::uint64_t>& dropped_input);

// Whether an output carries a new position worth publishing as a pose.
inline bool has_new_position(const PipelineOutput& out) {
  return out.estimate.accepted && out.estimate.has_position;
}

}  // namespace hopnav::messages
