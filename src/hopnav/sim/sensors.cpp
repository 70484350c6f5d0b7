#include "hopnav/sim/sensors.hpp"

#include <cmath>

namespace hopnav {
namespace {
// Half-width of the central difference behind the body rates.
constexpr double kRateHalfStepS = 1e-3;
constexpr double kDegToRad = M_PI / 180.0;

// White noise of standard deviation `sigma`; exactly 0 when sigma is 0.
}  // namespace

double draw(std::mt19937_64& rng, double sigma) {
  if (sigma <= 0.0) return 0.0;
  return std::normal_distribution<double>(0.0, sigma)(rng);
}

Eigen::Vector3d body_rates(const AttitudeAt& attitude, double t) {
  const Eigen::Quaterniond a = attitude(t - kRateHalfStepS), b = attitude(t + kRateHalfStepS);
  const Eigen::AngleAxisd delta(a.conjugate() * b);  // in body axes
  return delta.axis() * delta.angle() / (2.0 * kRateHalfStepS);
}

GaussMarkov::GaussMarkov(double sigma, double tau_s, std::mt19937_64& rng) : sigma_(sigma), tau_(tau_s) {
  value_ = draw(rng, sigma_);  // stationary from the start
}

double GaussMarkov::step(double dt_s, std::mt19937_64& rng) {
  if (sigma_ <= 0.0) return 0.0;
  const double phi = std::exp(-dt_s / tau_);
  value_ = phi * value_ + draw(rng, sigma_ * std::sqrt(1.0 - phi * phi));
  return value_;
}

std::vector<ImuSample> simulate_imu(const AttitudeAt& attitude, double start_s, double end_s, double rate_hz,
                                    double phase_s, const NoiseOptions& noise, std::mt19937_64& rng) {
  const double attitude_sigma = noise.attitude_sigma_deg * kDegToRad;
  const double gyro_sigma = noise.gyro_sigma_dps * kDegToRad;
  const double dt = 1.0 / rate_hz;
  const Eigen::Quaterniond yaw_bias(Eigen::AngleAxisd(noise.yaw_bias_deg * kDegToRad, Eigen::Vector3d::UnitZ()));
  // The AHRS's slow errors: tilt in body axes, heading about the vertical.
  GaussMarkov roll(noise.tilt_error_deg * kDegToRad, noise.attitude_error_tau_s, rng);
  GaussMarkov pitch(noise.tilt_error_deg * kDegToRad, noise.attitude_error_tau_s, rng);
  GaussMarkov heading(noise.heading_error_deg * kDegToRad, noise.attitude_error_tau_s, rng);
  const double walk = noise.gyro_bias_walk_dps_per_sqrt_s * kDegToRad * std::sqrt(dt);
  const double turn_on = noise.gyro_bias_dps * kDegToRad;
  Eigen::Vector3d gyro_bias(draw(rng, turn_on), draw(rng, turn_on), draw(rng, turn_on));
  std::vector<ImuSample> out;
  for (long k = 0;; ++k) {
    const double t = start_s + phase_s + static_cast<double>(k) * dt;
    if (t > end_s) break;
    const Eigen::Vector3d small(draw(rng, attitude_sigma), draw(rng, attitude_sigma), draw(rng, attitude_sigma));
    const Eigen::Quaterniond error = small.norm() > 0.0
                                         ? Eigen::Quaterniond(Eigen::AngleAxisd(small.norm(), small.normalized()))
                                         : Eigen::Quaterniond::Identity();
    const double r = roll.step(dt, rng), p = pitch.step(dt, rng), h = heading.step(dt, rng);
    const Eigen::Quaterniond tilt = Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY());
    const Eigen::Quaterniond heading_error(Eigen::AngleAxisd(h, Eigen::Vector3d::UnitZ()));
    ImuSample s;
    s.t_ns = to_ns(t);
    s.attitude = (yaw_bias * heading_error * attitude(t) * tilt * error).normalized();
    s.body_rates = body_rates(attitude, t) + gyro_bias +
                   Eigen::Vector3d(draw(rng, gyro_sigma), draw(rng, gyro_sigma), draw(rng, gyro_sigma));
    gyro_bias += Eigen::Vector3d(draw(rng, walk), draw(rng, walk), draw(rng, walk));
    out.push_back(s);
  }
  return out;
}

std::vector<AltitudeSample> simulate_altitude(const AltitudeAt& altitude, double start_s, double end_s,
                                              double rate_hz, double phase_s, const NoiseOptions& noise,
                                              std::mt19937_64& rng) {
  std::vector<AltitudeSample> out;
  const double walk = noise.altitude_walk_m_per_sqrt_s * std::sqrt(1.0 / rate_hz);
  double drift = 0.0;  // zeroed at the start, as a barometer is at take-off
  for (long k = 0;; ++k) {
    const double t = start_s + phase_s + static_cast<double>(k) / rate_hz;
    if (t > end_s) break;
    out.push_back({to_ns(t), altitude(t) + noise.altitude_bias_m + drift + draw(rng, noise.altitude_sigma_m)});
    drift += draw(rng, walk);
  }
  return out;
}

}  // namespace hopnav
