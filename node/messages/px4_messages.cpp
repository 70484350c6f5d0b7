#include "messages/px4_messages.hpp"

#include <cmath>
#include <limits>

namespace hopnav::messages {
namespace {
constexpr double kPx4MaxQuaternionNormError = 0.01;  // as the ROS IMU input's
constexpr float kPx4Invalid = std::numeric_limits<float>::quiet_NaN();
// lat_lon_reset_counter is a uint8 that wraps.
constexpr int kCounterModulo = 256;

template <typename T>
Decoded<T> px4_dropped(const char* reason) {
  return {std::nullopt, reason};
}

std::uint64_t to_px4_us(std::int64_t t_ns) { return t_ns > 0 ? static_cast<std::uint64_t>(t_ns / kNanosPerMicro) : 0; }
std::uint8_t reset_counter(const Estimate& e) { return static_cast<std::uint8_t>(e.resets % kCounterModulo); }

// Both layouts (1.15's and 1.16's) have these fields, by the same names.
template <typename LocalPosition>
Decoded<AltitudeInput> height_of(const LocalPosition& msg) {
  double height = std::numeric_limits<double>::quiet_NaN();
  if (msg.dist_bottom_valid() && std::isfinite(msg.dist_bottom())) {
    height = msg.dist_bottom();
  } else if (msg.z_valid() && std::isfinite(msg.z())) {
    height = -msg.z();
  } else {
    return px4_dropped<AltitudeInput>("px4_height_invalid");
  }
  if (!(height > 0.0)) return px4_dropped<AltitudeInput>("px4_height_not_above_ground");
  const auto t_ns = px4_sample_ns(msg.timestamp_sample(), msg.timestamp());
  if (!t_ns) return px4_dropped<AltitudeInput>("px4_stamp_out_of_range");
  return {AltitudeInput{*t_ns, height}, ""};
}

// The fields 1.15's VehicleGlobalPosition shares with 1.16's.
template <typename GlobalPosition>
GlobalPosition global_position_of(const Estimate& e) {
  GlobalPosition m;
  m.timestamp(0);
  m.timestamp_sample(to_px4_us(e.t_ns));
  m.lat(e.position.lat);
  m.lon(e.position.lon);
  m.alt(kPx4Invalid);
  m.alt_ellipsoid(kPx4Invalid);
  m.delta_alt(0.0F);
  m.lat_lon_reset_counter(reset_counter(e));
  m.alt_reset_counter(0);
  m.eph(static_cast<float>(e.sigma_m()));
  m.epv(kPx4Invalid);
  m.terrain_alt(kPx4Invalid);
  m.terrain_alt_valid(false);
  m.dead_reckoning(false);
  return m;
}
}  // namespace

std::optional<std::int64_t> px4_sample_ns(std::uint64_t timestamp_sample_us, std::uint64_t timestamp_us) {
  const std::uint64_t us = timestamp_sample_us != 0 ? timestamp_sample_us : timestamp_us;
  constexpr auto kMaxUs = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max() / kNanosPerMicro);
  if (us > kMaxUs) return std::nullopt;  // found by fuzz_sensor_messages: the product overflowed
  return static_cast<std::int64_t>(us) * kNanosPerMicro;
}

Decoded<Eigen::Vector3d> decode_px4_gyro(const px4_msgs::msg::SensorCombined& msg) {
  const auto& g = msg.gyro_rad();
  const Eigen::Vector3d rates(g[0], g[1], g[2]);
  if (!rates.allFinite()) return px4_dropped<Eigen::Vector3d>("px4_gyro_not_finite");
  return {rates, ""};
}

Decoded<AttitudeInput> decode_px4_attitude(const px4_msgs::msg::VehicleAttitude& msg, const Eigen::Vector3d& body_rates) {
  const auto& q = msg.q();
  const Eigen::Quaterniond attitude(q[0], q[1], q[2], q[3]);  // PX4: (w, x, y, z)
  if (!attitude.coeffs().allFinite() || std::abs(attitude.norm() - 1.0) > kPx4MaxQuaternionNormError) {
    return px4_dropped<AttitudeInput>("px4_attitude_invalid");
  }
  const auto t_ns = px4_sample_ns(msg.timestamp_sample(), msg.timestamp());
  if (!t_ns) return px4_dropped<AttitudeInput>("px4_stamp_out_of_range");
  AttitudeInput out;
  out.t_ns = *t_ns;
  out.attitude = attitude.normalized();
  out.body_rates = body_rates;
  return {out, ""};
}

Decoded<AltitudeInput> decode_px4_height(const px4_msgs::msg::VehicleLocalPosition& msg) { return height_of(msg); }
Decoded<AltitudeInput> decode_px4_height(const px4_msgs_1_15::msg::VehicleLocalPosition& msg) { return height_of(msg); }

bool is_px4_fix(const Estimate& e) {
  return e.accepted && e.has_position && e.state == TrackState::registered && std::isfinite(e.sigma_m());
}

px4_msgs::msg::VehicleGlobalPosition to_px4_global_position(const Estimate& e) {
  auto m = global_position_of<px4_msgs::msg::VehicleGlobalPosition>(e);
  m.lat_lon_valid(true);
  m.alt_valid(false);
  m.delta_terrain(0.0F);
  m.terrain_reset_counter(0);
  return m;
}

px4_msgs_1_15::msg::VehicleGlobalPosition to_px4_1_15_global_position(const Estimate& e) {
  return global_position_of<px4_msgs_1_15::msg::VehicleGlobalPosition>(e);
}

px4_msgs::msg::AuxGlobalPosition to_px4_aux_global_position(const Estimate& e, int source_id) {
  px4_msgs::msg::AuxGlobalPosition m;
  m.timestamp(0);
  m.timestamp_sample(to_px4_us(e.t_ns));
  m.id(static_cast<std::uint8_t>(source_id));
  m.source(px4_msgs::msg::AuxGlobalPosition_Constants::SOURCE_VISION);
  m.lat(e.position.lat);
  m.lon(e.position.lon);
  m.alt(kPx4Invalid);
  m.eph(static_cast<float>(e.sigma_m()));
  m.epv(kPx4Invalid);
  m.lat_lon_reset_counter(reset_counter(e));
  return m;
}

}  // namespace hopnav::messages
