#include "hopnav/sim/scenario.hpp"

#include <filesystem>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/config/paths.hpp"
#include "hopnav/core/error.hpp"

namespace hopnav {

Scenario Scenario::from_json(const nlohmann::json& j, const std::string& base) {
  Scenario s;
  JsonReader in(j, "");
  s.name = in.text("name", "");
  if (s.name.empty()) throw Error("scenario: 'name' is required");
  s.seed = static_cast<unsigned>(in.integer("seed", 1, 0, 2147483647));
  s.imu_rate_hz = in.number("imu_rate_hz", s.imu_rate_hz, 1.0, 1000.0);
  s.altitude_rate_hz = in.number("altitude_rate_hz", s.altitude_rate_hz, 0.5, 1000.0);
  s.max_frames = in.integer("max_frames", 0, 0, 10000000);

  JsonReader map = in.child("map");
  s.map.read(map);
  map.finish();
  if (s.map.rasters.empty()) throw Error("scenario: 'map.rasters' is required");
  for (auto& r : s.map.rasters) r = resolve_path(r, base);
  if (!s.map.cache_file.empty()) s.map.cache_file = resolve_path(s.map.cache_file, base);

  JsonReader world = in.child("world");
  s.world = s.map;
  s.world.rasters.clear();
  s.world.px_per_m = 0.0;
  s.world.cache_file.clear();  // the other date's pixels are not the map's
  s.world.read(world);
  world.finish();
  if (!s.world.cache_file.empty()) s.world.cache_file = resolve_path(s.world.cache_file, base);
  if (s.world.rasters.empty()) s.world.rasters = s.map.rasters;
  else for (auto& r : s.world.rasters) r = resolve_path(r, base);

  JsonReader t = in.child("trajectory");
  TrajectoryOptions& tr = s.trajectory;
  tr.kind = t.choice("kind", tr.kind, {"log", "lawnmower"});
  tr.file = resolve_path(t.text("file", ""), base);
  tr.from_index = t.integer("from_index", tr.from_index, 0, 100000000);
  tr.to_index = t.integer("to_index", tr.to_index, -1, 100000000);
  tr.airborne_only = t.boolean("airborne_only", tr.airborne_only);
  tr.placement = t.choice("placement", tr.placement, {"fit"});
  tr.altitude_m = t.number("altitude_m", tr.altitude_m, 1.0, 100000.0);
  tr.speed_mps = t.number("speed_mps", tr.speed_mps, 0.1, 1000.0);
  tr.line_spacing_m = t.number("line_spacing_m", tr.line_spacing_m, 1.0, 1e6);
  tr.margin_m = t.number("margin_m", tr.margin_m, 0.0, 1e6);
  tr.yaw_follows_track = t.boolean("yaw_follows_track", tr.yaw_follows_track);
  t.finish();
  if (tr.kind == "log" && tr.file.empty()) throw Error("scenario: 'trajectory.file' is required for kind \"log\"");
  if (tr.to_index >= 0 && tr.to_index < tr.from_index) {
    throw Error("scenario: 'trajectory.to_index' is before 'trajectory.from_index'");
  }

  JsonReader c = in.child("camera");
  s.camera.read(c);
  c.finish();

  JsonReader n = in.child("noise");
  s.noise_profile = n.choice("profile", s.noise_profile, {"clean", "realistic"});
  s.noise = hopnav::noise_profile(s.noise_profile);
  NoiseOptions& no = s.noise;
  no.image_sigma = n.number("image_sigma", no.image_sigma, 0.0, 255.0);
  no.blur_px = n.number("blur_px", no.blur_px, 0.0, 50.0);
  no.jpeg_quality = n.integer("jpeg_quality", no.jpeg_quality, 0, 100);
  no.gain = n.number_pair("gain", no.gain, 0.05, 20.0);
  no.gamma = n.number_pair("gamma", no.gamma, 0.05, 20.0);
  no.vignetting = n.number("vignetting", no.vignetting, 0.0, 1.0);
  no.colour_shift = n.number("colour_shift", no.colour_shift, 0.0, 0.9);
  no.segment_s = n.number("segment_s", no.segment_s, 0.1, 1e6);
  no.attitude_sigma_deg = n.number("attitude_sigma_deg", no.attitude_sigma_deg, 0.0, 90.0);
  no.yaw_bias_deg = n.number("yaw_bias_deg", no.yaw_bias_deg, -180.0, 180.0);
  no.gyro_sigma_dps = n.number("gyro_sigma_dps", no.gyro_sigma_dps, 0.0, 1000.0);
  no.altitude_sigma_m = n.number("altitude_sigma_m", no.altitude_sigma_m, 0.0, 1000.0);
  no.altitude_bias_m = n.number("altitude_bias_m", no.altitude_bias_m, -1e4, 1e4);
  no.line_delay_us = n.number("line_delay_us", no.line_delay_us, 0.0, 1e4);
  no.exposure_ms = n.number("exposure_ms", no.exposure_ms, 0.0, 1000.0);
  no.exposure_step_ev = n.number("exposure_step_ev", no.exposure_step_ev, 0.0, 4.0);
  no.exposure_step_interval_s = n.number("exposure_step_interval_s", no.exposure_step_interval_s, 0.0, 1e6);
  no.gyro_bias_dps = n.number("gyro_bias_dps", no.gyro_bias_dps, 0.0, 100.0);
  no.gyro_bias_walk_dps_per_sqrt_s = n.number("gyro_bias_walk_dps_per_sqrt_s", no.gyro_bias_walk_dps_per_sqrt_s, 0.0, 10.0);
  no.tilt_error_deg = n.number("tilt_error_deg", no.tilt_error_deg, 0.0, 90.0);
  no.heading_error_deg = n.number("heading_error_deg", no.heading_error_deg, 0.0, 180.0);
  no.attitude_error_tau_s = n.number("attitude_error_tau_s", no.attitude_error_tau_s, 0.01, 1e6);
  no.altitude_walk_m_per_sqrt_s = n.number("altitude_walk_m_per_sqrt_s", no.altitude_walk_m_per_sqrt_s, 0.0, 100.0);
  no.camera_time_offset_ms = n.number("camera_time_offset_ms", no.camera_time_offset_ms, -1000.0, 1000.0);
  no.frame_jitter_ms = n.number("frame_jitter_ms", no.frame_jitter_ms, 0.0, 1000.0);
  no.frame_drop_rate = n.number("frame_drop_rate", no.frame_drop_rate, 0.0, 0.9);
  n.finish();

  JsonReader tr_in = in.child("terrain");
  TerrainOptions& te = s.terrain;
  te.dem = tr_in.text("dem", te.dem);
  if (!te.dem.empty()) te.dem = resolve_path(te.dem, base);
  te.relief_m = tr_in.number("relief_m", te.relief_m, 0.0, 10000.0);
  te.wavelength_m = tr_in.number("wavelength_m", te.wavelength_m, 10.0, 1e6);
  te.hurst = tr_in.number("hurst", te.hurst, 0.1, 1.0);
  te.px_per_m = tr_in.number("px_per_m", te.px_per_m, 0.001, 100.0);
  JsonReader ca_in = tr_in.child("canopy");
  CanopyOptions& ca = te.canopy;
  ca.height_m = ca_in.number("height_m", ca.height_m, 0.0, 200.0);
  ca.share = ca_in.number("share", ca.share, 0.0, 0.99);
  ca.smooth_m = ca_in.number("smooth_m", ca.smooth_m, 0.0, 50.0);
  ca.px_per_m = ca_in.number("px_per_m", ca.px_per_m, 0.01, 100.0);
  ca_in.finish();
  tr_in.finish();
  in.finish();
  return s;
}

Scenario Scenario::load(const std::string& file) {
  const std::string base = std::filesystem::path(file).parent_path().string();
  try {
    return from_json(read_json_file(file), base.empty() ? "." : base);
  } catch (const Error& e) {
    throw Error(std::string("scenario '") + file + "': " + e.what());
  }
}

nlohmann::json Scenario::to_json() const {
  return {{"name", name},
          {"seed", seed},
          {"imu_rate_hz", imu_rate_hz},
          {"altitude_rate_hz", altitude_rate_hz},
          {"max_frames", max_frames},
          {"map", map.to_json()},
          {"world", world.to_json()},
          {"trajectory",
           {{"kind", trajectory.kind}, {"file", trajectory.file}, {"from_index", trajectory.from_index},
            {"to_index", trajectory.to_index}, {"airborne_only", trajectory.airborne_only},
            {"placement", trajectory.placement}, {"altitude_m", trajectory.altitude_m},
            {"speed_mps", trajectory.speed_mps}, {"line_spacing_m", trajectory.line_spacing_m},
            {"margin_m", trajectory.margin_m}, {"yaw_follows_track", trajectory.yaw_follows_track}}},
          {"camera", camera.to_json()},
          {"noise",
           {{"image_sigma", noise.image_sigma}, {"blur_px", noise.blur_px},
            {"jpeg_quality", noise.jpeg_quality}, {"gain", noise.gain}, {"gamma", noise.gamma},
            {"vignetting", noise.vignetting}, {"colour_shift", noise.colour_shift}, {"segment_s", noise.segment_s},
            {"attitude_sigma_deg", noise.attitude_sigma_deg}, {"yaw_bias_deg", noise.yaw_bias_deg},
            {"gyro_sigma_dps", noise.gyro_sigma_dps}, {"altitude_sigma_m", noise.altitude_sigma_m},
            {"altitude_bias_m", noise.altitude_bias_m}, {"profile", noise_profile},
            {"line_delay_us", noise.line_delay_us},
            {"exposure_ms", noise.exposure_ms}, {"exposure_step_ev", noise.exposure_step_ev},
            {"exposure_step_interval_s", noise.exposure_step_interval_s}, {"gyro_bias_dps", noise.gyro_bias_dps},
            {"gyro_bias_walk_dps_per_sqrt_s", noise.gyro_bias_walk_dps_per_sqrt_s},
            {"tilt_error_deg", noise.tilt_error_deg}, {"heading_error_deg", noise.heading_error_deg},
            {"attitude_error_tau_s", noise.attitude_error_tau_s},
            {"altitude_walk_m_per_sqrt_s", noise.altitude_walk_m_per_sqrt_s},
            {"camera_time_offset_ms", noise.camera_time_offset_ms}, {"frame_jitter_ms", noise.frame_jitter_ms},
            {"frame_drop_rate", noise.frame_drop_rate}}},
          {"terrain",
           {{"dem", terrain.dem}, {"relief_m", terrain.relief_m}, {"wavelength_m", terrain.wavelength_m},
            {"hurst", terrain.hurst}, {"px_per_m", terrain.px_per_m},
            {"canopy",
             {{"height_m", terrain.canopy.height_m}, {"share", terrain.canopy.share},
              {"smooth_m", terrain.canopy.smooth_m}, {"px_per_m", terrain.canopy.px_per_m}}}}}};
}

}  // namespace hopnav
