#include "hopnav/core/error.hpp"
#include "hopnav/sim/scenario.hpp"

namespace hopnav {

// The realistic profile: a small multirotor with a MEMS IMU, a magnetometer
// heading, a barometer and an unsynchronised rolling-shutter camera. Each
// value and where it comes from is in docs/simulator.md ("Realistic profile").
NoiseOptions noise_profile(const std::string& name) {
  NoiseOptions n;
  if (name == "clean") return n;
  if (name != "realistic") throw Error("scenario: unknown noise profile '" + name + "' (clean, realistic)");
  // Camera
  n.line_delay_us = 30.0;             // a 480-line readout in ~15 ms
  n.exposure_ms = 2.0;                // 1/500 s in daylight
  n.exposure_step_ev = 1.0 / 3.0;     // one auto-exposure step ...
  n.exposure_step_interval_s = 30.0;  // ... every half minute on average
  // Inertial (BMI088-class gyro on vibration mounts, AHRS attitude)
  n.gyro_sigma_dps = 0.1;
  n.gyro_bias_dps = 0.1;
  n.gyro_bias_walk_dps_per_sqrt_s = 0.002;
  n.attitude_sigma_deg = 0.1;
  n.tilt_error_deg = 0.5;
  n.heading_error_deg = 2.0;
  n.attitude_error_tau_s = 60.0;
  // Barometer (MS5611-class), zeroed at take-off
  n.altitude_sigma_m = 0.3;
  n.altitude_walk_m_per_sqrt_s = 0.1;
  // Timing
  n.camera_time_offset_ms = 15.0;
  n.frame_jitter_ms = 3.0;
  n.frame_drop_rate = 0.02;
  return n;
}

}  // namespace hopnav
