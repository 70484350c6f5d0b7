#pragma once
#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopnav/frame/camera_model.hpp"
#include "hopnav/geo/map_options.hpp"

namespace hopnav {

struct TrajectoryOptions {
  std::string kind = "log";  // "log" (IMAV 2014 format) or "lawnmower"
  // log
  std::string file;
  int from_index = 0;      // first log image index used
  int to_index = -1;       // last one; -1: to the end
  bool airborne_only = true;
  std::string placement = "fit";
  // lawnmower
  double altitude_m = 80.0;
  double speed_mps = 5.0;
  double line_spacing_m = 50.0;
  double margin_m = 0.0;   // extra distance kept from the edge of the imagery
  bool yaw_follows_track = true;
};

struct NoiseOptions {
  double image_sigma = 0.0;     // grey levels
  double blur_px = 0.0;         // Gaussian sigma
  int jpeg_quality = 0;         // 0: no compression
  std::array<double, 2> gain{1.0, 1.0};
  std::array<double, 2> gamma{1.0, 1.0};
  double vignetting = 0.0;      // brightness lost at the image corners (0..1)
  double colour_shift = 0.0;    // per-channel gains drawn in [1 - c, 1 + c] per segment (colour frames)
  double segment_s = 20.0;      // photometric values are drawn per segment and drift between
  double attitude_sigma_deg = 0.0;
  double yaw_bias_deg = 0.0;
  double gyro_sigma_dps = 0.0;
  double altitude_sigma_m = 0.0;
  double altitude_bias_m = 0.0;

  // The errors that make dead reckoning drift (docs/simulator.md, "Realistic
  // profile", gives each one's typical value and its source). 0 / empty: none.
  // Camera
  // (lens distortion is the camera's: camera.distortion, rendered and handed on)
  double line_delay_us = 0.0;           // rolling shutter: delay between consecutive rows
  double exposure_ms = 0.0;             // motion blur over the exposure
  double exposure_step_ev = 0.0;        // auto-exposure steps of this size ...
  double exposure_step_interval_s = 0.0;  // ... at this mean interval (Poisson)
  // Sensors
  double gyro_bias_dps = 0.0;                  // turn-on bias, per axis, 1 sigma
  double gyro_bias_walk_dps_per_sqrt_s = 0.0;  // the bias's random walk
  double tilt_error_deg = 0.0;        // AHRS roll and pitch error, 1 sigma ...
  double heading_error_deg = 0.0;     // ... its yaw error ...
  double attitude_error_tau_s = 60.0;  // ... both correlated over this time (Gauss-Markov)
  double altitude_walk_m_per_sqrt_s = 0.0;     // barometric drift (random walk from 0 at the start)
  double camera_time_offset_ms = 0.0;          // frame stamps minus true capture times
  double frame_jitter_ms = 0.0;                // capture time's spread around the nominal rate, 1 sigma
  double frame_drop_rate = 0.0;                // share of frames never delivered
};

// The values of one noise profile: "clean" (every error 0) or "realistic"
// (a small multirotor's, docs/simulator.md). A scenario's noise section
// starts from its "profile" and its own keys override.
NoiseOptions noise_profile(const std::string& name);

// Tree canopy on the ground (docs/simulator.md, "Objects above the ground"):
// the darkest greenish share of the world imagery taken as crowns of one
// height, so that frames see trees standing up (relief displacement, flow
// parallax) while the ground truth and the DEM stay on the ground.
struct CanopyOptions {
  double height_m = 0.0;    // the crowns' height above the ground; 0: none
  double share = 0.0;       // the darkest share of the imagery (grey level); its greenish pixels are canopy, (0, 1)
  double smooth_m = 1.5;    // Gaussian rounding of the crowns (also bounds their slopes)
  double px_per_m = 1.0;    // the canopy's grid (no finer than the world's)

  bool enabled() const { return height_m > 0.0 && share > 0.0; }
};

// Relief under the flight (docs/simulator.md, "Terrain").
struct TerrainOptions {
  std::string dem;              // a DEM/DSM raster (any GDAL format), metres
  double relief_m = 0.0;        // else, when > 0: synthetic relief of this height range over the imagery ...
  double wavelength_m = 800.0;  // ... its largest hills' size ...
  double hurst = 0.8;           // ... and roughness (fractal Hurst exponent; real terrain 0.7-0.9)
  double px_per_m = 0.5;        // the heights' grid (no finer than the map's)
  CanopyOptions canopy;         // objects above that ground (possible on flat ground too)

  bool ground_enabled() const { return !dem.empty() || relief_m > 0.0; }
};

// A scenario file (../shared/docs/evaluation.md); relative paths resolve
// against the file's folder; unknown keys are errors.
struct Scenario {
  std::string name;
  unsigned seed = 1;
  MapOptions map;
  MapOptions world;  // rasters default to the map's (single source)
  TrajectoryOptions trajectory;
  CameraOptions camera;
  NoiseOptions noise;
  std::string noise_profile = "clean";
  TerrainOptions terrain;
  double imu_rate_hz = 50.0;
  double altitude_rate_hz = 20.0;
  int max_frames = 0;  // 0: all

  static Scenario from_json(const nlohmann::json& j, const std::string& base_dir);
  static Scenario load(const std::string& file);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
