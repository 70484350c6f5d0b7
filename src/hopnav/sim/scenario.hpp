#pragma once
#include <array>
#include <nlohmann/json.hpp>
#include <string>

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
  double imu_rate_hz = 50.0;
  double altitude_rate_hz = 20.0;
  int max_frames = 0;  // 0: all

  static Scenario from_json(const nlohmann::json& j, const std::string& base_dir);
  static Scenario load(const std::string& file);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
