#include "hopnav/localizer/localizer_options.hpp"

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/search/correlation_signal.hpp"

namespace hopnav {

void LocalizerOptions::read(JsonReader& in) {
  motion = in.choice("motion", motion, {"homography", "motion_field", "none"});
  register_frames = in.boolean("register_frames", register_frames);
  matcher = in.choice("matcher", matcher, {"hop", "ncc", "gradient_ncc", "orb", "sift"});
  ncc_min_score = in.number("ncc_min_score", ncc_min_score, -1.0, 1.0);
  gradient_signal = in.choice("gradient_signal", gradient_signal, correlation_signal_names());
  gradient_blur_px = in.number("gradient_blur_px", gradient_blur_px, 0.0, 20.0);
  JsonReader f = in.child("features");
  features.features = f.integer("count", features.features, 10, 100000);
  features.ratio = f.number("ratio", features.ratio, 0.1, 1.0);
  features.ransac_px = f.number("ransac_px", features.ransac_px, 0.1, 100.0);
  features.min_inliers = f.integer("min_inliers", features.min_inliers, 4, 100000);
  f.finish();
  frame_margin_px = in.integer("frame_margin_px", frame_margin_px, 0, 256);
  min_coverage = in.number("min_coverage", min_coverage, 0.0, 1.0);
  min_contrast = in.number("min_contrast", min_contrast, 0.0, 128.0);
  max_sensor_gap_s = in.number("max_sensor_gap_s", max_sensor_gap_s, 0.001, 60.0);
  md_rise_limit = in.number("md_rise_limit", md_rise_limit, 0.0, 1.0);
  md_history = in.integer("md_history", md_history, 1, 10000);
  global_min_psr = in.number("global_min_psr", global_min_psr, 0.0, 1000.0);
  gate_sigmas = in.number("gate_sigmas", gate_sigmas, 0.0, 1000.0);
  confirm_reinit = in.boolean("confirm_reinit", confirm_reinit);
  reinit_jump_md_margin = in.number("reinit_jump_md_margin", reinit_jump_md_margin, -1.0, 1.0);
  reinit_radius_m = in.number("reinit_radius_m", reinit_radius_m, 0.0, 1e7);
  reinit_after_failures = in.integer("reinit_after_failures", reinit_after_failures, 1, 100000);
  reinit_sigma_m = in.number("reinit_sigma_m", reinit_sigma_m, 0.1, 1e6);
  fix_sigma_px = in.number("fix_sigma_px", fix_sigma_px, 0.01, 1000.0);
  flow_sigma_fraction = in.number("flow_sigma_fraction", flow_sigma_fraction, 0.0, 10.0);
  flow_sigma_floor_m = in.number("flow_sigma_floor_m", flow_sigma_floor_m, 0.0, 1000.0);
  max_speed_mps = in.number("max_speed_mps", max_speed_mps, 0.1, 1e5);
  max_frame_gap_s = in.number("max_frame_gap_s", max_frame_gap_s, 0.01, 1e6);
  JsonReader t = in.child("tracker");
  tracker.max_corners = t.integer("max_corners", tracker.max_corners, 8, 10000);
  tracker.detect_scale = t.number("detect_scale", tracker.detect_scale, 0.1, 1.0);
  tracker.min_tracks = t.integer("min_tracks", tracker.min_tracks, 8, 10000);
  tracker.track_scale = t.number("track_scale", tracker.track_scale, 0.1, 1.0);
  tracker.lk_window_px = t.integer("lk_window_px", tracker.lk_window_px, 5, 101);
  tracker.lk_levels = t.integer("lk_levels", tracker.lk_levels, 0, 8);
  tracker.lk_backward_levels = t.integer("lk_backward_levels", tracker.lk_backward_levels, 0, 8);
  tracker.forward_backward = t.boolean("forward_backward", tracker.forward_backward);
  t.finish();
}

nlohmann::json LocalizerOptions::to_json() const {
  return {{"motion", motion},
          {"register_frames", register_frames},
          {"matcher", matcher},
          {"ncc_min_score", ncc_min_score},
          {"gradient_signal", gradient_signal},
          {"gradient_blur_px", gradient_blur_px},
          {"features",
           {{"count", features.features},
            {"ratio", features.ratio},
            {"ransac_px", features.ransac_px},
            {"min_inliers", features.min_inliers}}},
          {"frame_margin_px", frame_margin_px},
          {"min_coverage", min_coverage},
          {"min_contrast", min_contrast},
          {"max_sensor_gap_s", max_sensor_gap_s},
          {"md_rise_limit", md_rise_limit},
          {"md_history", md_history},
          {"global_min_psr", global_min_psr},
          {"gate_sigmas", gate_sigmas},
          {"confirm_reinit", confirm_reinit},
          {"reinit_jump_md_margin", reinit_jump_md_margin},
          {"reinit_radius_m", reinit_radius_m},
          {"reinit_after_failures", reinit_after_failures},
          {"reinit_sigma_m", reinit_sigma_m},
          {"fix_sigma_px", fix_sigma_px},
          {"flow_sigma_fraction", flow_sigma_fraction},
          {"flow_sigma_floor_m", flow_sigma_floor_m},
          {"max_speed_mps", max_speed_mps},
          {"max_frame_gap_s", max_frame_gap_s},
          {"tracker",
           {{"max_corners", tracker.max_corners}, {"detect_scale", tracker.detect_scale},
            {"min_tracks", tracker.min_tracks}, {"track_scale", tracker.track_scale},
            {"lk_window_px", tracker.lk_window_px}, {"lk_levels", tracker.lk_levels},
            {"lk_backward_levels", tracker.lk_backward_levels},
            {"forward_backward", tracker.forward_backward}}}};
}

}  // namespace hopnav
