#pragma once
#include <Eigen/Geometry>
#include <chrono>
#include <cstdint>
#include <opencv2/core.hpp>
#include <variant>

namespace hopnav {

using SteadyTime = std::chrono::steady_clock::time_point;

// What enters the localiser pipeline, stamped with the sensor's time (ns)
// and the moment it arrived (for latency).
struct ImageInput {
  std::int64_t t_ns = 0;
  cv::Mat grey;  // CV_8UC1, the camera's size
  SteadyTime arrived{};
};

struct AttitudeInput {
  std::int64_t t_ns = 0;
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body FRD into local NED
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();           // rad/s, FRD
};

struct AltitudeInput {
  std::int64_t t_ns = 0;
  double altitude_m = 0.0;  // above the ground
};

using PipelineInput = std::variant<ImageInput, AttitudeInput, AltitudeInput>;

}  // namespace hopnav
