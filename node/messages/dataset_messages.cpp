#include "messages/dataset_messages.hpp"

#include <cstring>
#include <limits>

#include "hopnav/core/error.hpp"
#include "messages/ros_frames.hpp"
#include "messages/stamp.hpp"
#include "sensor_msgs/msg/NavSatStatus.h"

namespace hopnav::messages {
namespace {
constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();
}

sensor_msgs::msg::Image to_image_message(std::int64_t t_ns, const cv::Mat& image, const std::string& frame_id) {
  sensor_msgs::msg::Image m;
  m.header().stamp(to_stamp(t_ns));
  m.header().frame_id(frame_id);
  if (image.type() == CV_8UC1) {
    m.encoding("mono8");
  } else if (image.type() == CV_8UC3) {
    m.encoding("bgr8");
  } else if (image.type() == CV_16UC1) {
    m.encoding("mono16");
  } else {
    throw Error("replay: frames must be 8-bit grey, 8-bit BGR or 16-bit grey");
  }
  m.width(static_cast<std::uint32_t>(image.cols));
  m.height(static_cast<std::uint32_t>(image.rows));
  m.is_bigendian(0);
  const size_t row = image.cols * image.elemSize();
  m.step(static_cast<std::uint32_t>(row));
  std::vector<std::uint8_t> data(row * image.rows);
  for (int y = 0; y < image.rows; ++y) std::memcpy(data.data() + y * row, image.ptr(y), row);
  m.data(std::move(data));
  return m;
}

sensor_msgs::msg::Imu to_imu_message(const ImuSample& s, ImuFrame frame) {
  sensor_msgs::msg::Imu m;
  m.header().stamp(to_stamp(s.t_ns));
  m.header().frame_id("base_link");
  const Eigen::Quaterniond q = frame == ImuFrame::enu_flu ? enu_flu_from_ned_frd(s.attitude) : s.attitude;
  const Eigen::Vector3d w = frame == ImuFrame::enu_flu ? flu_to_frd(s.body_rates) : s.body_rates;  // self-inverse
  m.orientation().x(q.x());
  m.orientation().y(q.y());
  m.orientation().z(q.z());
  m.orientation().w(q.w());
  m.angular_velocity().x(w.x());
  m.angular_velocity().y(w.y());
  m.angular_velocity().z(w.z());
  // ROS: all zeros = covariance unknown; -1 in [0] = no such measurement.
  std::array<double, 9> no_data{};
  no_data[0] = -1.0;
  m.linear_acceleration_covariance(no_data);
  return m;
}

mavros_msgs::msg::Altitude to_altitude_message(const AltitudeSample& s) {
  mavros_msgs::msg::Altitude m;
  m.header().stamp(to_stamp(s.t_ns));
  m.header().frame_id("map");
  const auto h = static_cast<float>(s.altitude_m);
  m.monotonic(h);
  m.local(h);
  m.relative(h);
  m.bottom_clearance(h);
  m.amsl(kUnknown);
  m.terrain(kUnknown);
  return m;
}

sensor_msgs::msg::NavSatFix to_gps_message(const GroundTruthRecord& g, double sigma_m) {
  using namespace sensor_msgs::msg;
  NavSatFix m;
  m.header().stamp(to_stamp(g.t_ns));
  m.header().frame_id("gps");
  m.status().status(NavSatStatus_Constants::STATUS_FIX);
  m.status().service(NavSatStatus_Constants::SERVICE_GPS);
  m.latitude(g.lat);
  m.longitude(g.lon);
  m.altitude(std::numeric_limits<double>::quiet_NaN());
  const double v = sigma_m * sigma_m;
  m.position_covariance({v, 0, 0, 0, v, 0, 0, 0, v});
  m.position_covariance_type(NavSatFix_Constants::COVARIANCE_TYPE_APPROXIMATED);
  return m;
}

}  // namespace hopnav::messages
