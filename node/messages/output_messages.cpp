#include "messages/output_messages.hpp"

#include <limits>

#include "messages/ros_frames.hpp"
#include "messages/stamp.hpp"
#include "sensor_msgs/msg/NavSatStatus.h"

namespace hopnav::messages {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string state_name(const PipelineOutput& out) {
  return out.estimate.accepted ? to_string(out.estimate.state) : "rejected";
}

}  // namespace

geographic_msgs::msg::GeoPoseWithCovarianceStamped to_geopose(const PipelineOutput& out) {
  geographic_msgs::msg::GeoPoseWithCovarianceStamped m;
  m.header().stamp(to_stamp(out.estimate.t_ns));
  m.header().frame_id(kEarthFrame);
  auto& pose = m.pose().pose();
  pose.position().latitude(out.estimate.position.lat);
  pose.position().longitude(out.estimate.position.lon);
  pose.position().altitude(kNaN);
  const Eigen::Quaterniond q =
      out.has_attitude ? enu_flu_from_ned_frd(out.attitude.attitude) : Eigen::Quaterniond::Identity();
  pose.orientation().x(q.x());
  pose.orientation().y(q.y());
  pose.orientation().z(q.z());
  pose.orientation().w(q.w());
  // Row-major 6 x 6 over (east, north, up, roll, pitch, yaw).
  std::array<double, 36> cov{};
  const cv::Matx22d& h = out.estimate.covariance_en_m2;
  cov[0] = h(0, 0);
  cov[1] = h(0, 1);
  cov[6] = h(1, 0);
  cov[7] = h(1, 1);
  cov[14] = kUnknownVariance;
  cov[21] = cov[28] = cov[35] = kUnknownVariance;
  m.pose().covariance(cov);
  return m;
}

sensor_msgs::msg::NavSatFix to_navsatfix(const PipelineOutput& out) {
  using namespace sensor_msgs::msg;
  NavSatFix m;
  m.header().stamp(to_stamp(out.estimate.t_ns));
  m.header().frame_id(kEarthFrame);
  const bool fix = out.estimate.has_position && out.estimate.state != TrackState::lost;
  m.status().status(fix ? NavSatStatus_Constants::STATUS_FIX : NavSatStatus_Constants::STATUS_NO_FIX);
  m.status().service(0);  // not a GNSS service: no bit applies
  m.latitude(out.estimate.position.lat);
  m.longitude(out.estimate.position.lon);
  m.altitude(kNaN);
  // Row-major 3 x 3, east-north-up (the message's convention).
  const cv::Matx22d& h = out.estimate.covariance_en_m2;
  m.position_covariance({h(0, 0), h(0, 1), 0, h(1, 0), h(1, 1), 0, 0, 0, kUnknownVariance});
  m.position_covariance_type(NavSatFix_Constants::COVARIANCE_TYPE_KNOWN);
  return m;
}

hopnav_msgs::msg::RegistrationStatus to_status(const PipelineOutput& out,
                                               const std::map<std::string, std::uint64_t>& dropped_input) {
  hopnav_msgs::msg::RegistrationStatus m;
  const Estimate& e = out.estimate;
  m.header().stamp(to_stamp(e.t_ns));
  m.header().frame_id(kEarthFrame);
  m.state(state_name(out));
  m.reason(hopnav::name_of(e.reason));
  m.search_level(to_string(e.level));
  m.global_search_running(e.global_search_running);
  m.md(e.md);
  m.psr(e.psr);
  m.particles(static_cast<std::uint32_t>(e.evaluated));
  m.sigma_m(e.sigma_m());
  m.latency_rectify_ms(e.times.rectify_ms);
  m.latency_flow_ms(e.times.flow_ms);
  m.latency_search_ms(e.times.search_ms);
  m.latency_global_ms(e.times.global_ms);
  m.latency_total_ms(out.latency_ms);
  m.frames_received(out.counters.images_received);
  m.frames_dropped_queue(out.counters.images_dropped_queue);
  std::vector<std::string> reasons;
  std::vector<std::uint64_t> counts;
  for (const auto& [reason, count] : out.rejected) {
    reasons.push_back(reason);
    counts.push_back(static_cast<std::uint64_t>(count));
  }
  for (const auto& [reason, count] : dropped_input) {
    reasons.push_back(reason);
    counts.push_back(count);
  }
  m.rejected_reasons(reasons);
  m.rejected_counts(counts);
  return m;
}

}  // namespace hopnav::messages
