#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "hopnav/core/units.hpp"
#include "hopnav/sim/scenario.hpp"

namespace hopnav {

struct ImuSample {
  std::int64_t t_ns = 0;
  Eigen::Quaterniond attitude;  // measured: body FRD into local NED
  Eigen::Vector3d body_rates;   // rad/s, body axes
};

struct AltitudeSample {
  std::int64_t t_ns = 0;
  double altitude_m = 0.0;  // barometric, above the flat ground
};

using AttitudeAt = std::function<Eigen::Quaterniond(double t)>;
using AltitudeAt = std::function<double(double t)>;

// White noise of standard deviation `sigma`; exactly 0 (and no draw) when
// sigma is 0, so an error that is off leaves every other random stream as it was.
double draw(std::mt19937_64& rng, double sigma);

// A first-order Gauss-Markov process: stationary spread `sigma`, correlation
// time `tau_s` (an AHRS's slowly wandering attitude error).
class GaussMarkov {
 public:
  GaussMarkov(double sigma, double tau_s, std::mt19937_64& rng);
  double step(double dt_s, std::mt19937_64& rng);  // the next value, dt_s later
  double value() const { return value_; }

 private:
  double sigma_, tau_, value_ = 0.0;
};

// Body rates of a rotating body: omega = 2 log(q(t-h)^-1 q(t+h)) / 2h.
Eigen::Vector3d body_rates(const AttitudeAt& attitude, double t);

// IMU at `rate_hz` starting `phase_s` after `start_s`: attitude with white
// noise, a constant yaw bias and an AHRS's slow tilt and heading errors
// (Gauss-Markov); body rates from the true attitude's derivative plus a
// turn-on bias that random-walks, plus white noise.
std::vector<ImuSample> simulate_imu(const AttitudeAt& attitude, double start_s, double end_s, double rate_hz,
                                    double phase_s, const NoiseOptions& noise, std::mt19937_64& rng);

// Barometric altitude at `rate_hz`: truth + constant bias + a random walk
// from 0 + white noise.
std::vector<AltitudeSample> simulate_altitude(const AltitudeAt& altitude, double start_s, double end_s,
                                              double rate_hz, double phase_s, const NoiseOptions& noise,
                                              std::mt19937_64& rng);

}  // namespace hopnav
