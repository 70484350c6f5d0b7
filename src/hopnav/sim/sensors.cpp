#include "hopnav/sim/sensors.hpp"

#include <cmath>

namespace hopnav {
namespace {
// Half-width of the central difference behind the body rates.
constexpr double kRateHalfStepS = 1e-3;
constexpr double kDegToRad = M_PI / 180.0;

// White noise of standard deviation `sigma`; exactly 0 when sigma is 0.
double draw(std::mt19937_64& rng, double sigma) {
  if (sigma <= 0.0) return 0.0;
  return std::normal_distribution<double>(0.0, sigma)(rng);
}
}  // namespace

std::int64_t to_ns(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1e9)); }

Eigen::Vector3d body_rates(const AttitudeAt& attitude, double t) {
  const Eigen::Quaterniond a = attitude(t - kRateHalfStepS), b = attitude(t + kRateHalfStepS);
  const Eigen::AngleAxisd delta(a.conjugate() * b);  // in body axes
  return delta.axis() * delta.angle() / (2.0 * kRateHalfStepS);
}

std::vector<ImuSample> simulate_imu(const AttitudeAt& attitude, double start_s, double end_s, double rate_hz,
                                    double phase_s, const NoiseOptions& noise, std::mt19937_64& rng) {
  const double attitude_sigma = noise.attitude_sigma_deg * kDegToRad;
  const double gyro_sigma = noise.gyro_sigma_dps * kDegToRad;
  const Eigen::Quaterniond yaw_bias(Eigen::AngleAxisd(noise.yaw_bias_deg * kDegToRad, Eigen::Vector3d::UnitZ()));
  std::vector<ImuSample> out;
  for (long k = 0;; ++k) {
    const double t = start_s + phase_s + static_cast<double>(k) / rate_hz;
    if (t > end_s) break;
    const Eigen::Vector3d small(draw(rng, attitude_sigma), draw(rng, attitude_sigma), draw(rng, attitude_sigma));
    const Eigen::Quaterniond error = small.norm() > 0.0
                                         ? Eigen::Quaterniond(Eigen::AngleAxisd(small.norm(), small.normalized()))
                                         : Eigen::Quaterniond::Identity();
    ImuSample s;
    s.t_ns = to_ns(t);
    s.attitude = (yaw_bias * attitude(t) * error).normalized();
    s.body_rates = body_rates(attitude, t) + Eigen::Vector3d(draw(rng, gyro_sigma), draw(rng, gyro_sigma), draw(rng, gyro_sigma));
    out.push_back(s);
  }
  return out;
}

std::vector<AltitudeSample> simulate_altitude(const AltitudeAt& altitude, double start_s, double end_s,
                                              double rate_hz, double phase_s, const NoiseOptions& noise,
                                              std::mt19937_64& rng) {
  std::vector<AltitudeSample> out;
  for (long k = 0;; ++k) {
    const double t = start_s + phase_s + static_cast<double>(k) / rate_hz;
    if (t > end_s) break;
    out.push_back({to_ns(t), altitude(t) + noise.altitude_bias_m + draw(rng, noise.altitude_sigma_m)});
  }
  return out;
}

}  // namespace hopnav
