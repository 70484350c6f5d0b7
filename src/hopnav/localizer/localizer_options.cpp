#include "hopnav/localizer/localizer_options.hpp"

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/search/correlation_signal.hpp"

namespace hopnav {

void LocalizerOptions::read(JsonReader& in) {
  motion = in.choice("motion", motion, {"homography", "motion_field", "none"}, "inter-frame translation: homography or motion_field (the paper's two), none (search around the last position: the paper's ablation)");
  register_frames = in.boolean("register_frames", register_frames, "false: optical flow only from the first fix (dead reckoning)");
  matcher = in.choice("matcher", matcher, {"hop", "cfog", "ncc", "gradient_ncc", "orb", "sift"}, "local search: hop (HOG particle search), cfog (oriented-gradient channels, also verifying global peaks), ncc (grey matchTemplate), gradient_ncc, orb / sift (keypoints + RANSAC homography); baselines for hop-eval");
  ncc_min_score = in.number("ncc_min_score", ncc_min_score, -1.0, 1.0, "ncc and gradient_ncc: the correlation peak a fix needs");
  gradient_signal = in.choice("gradient_signal", gradient_signal, correlation_signal_names(), "gradient_ncc: the signal it correlates (as global.signal)");
  gradient_blur_px = in.number("gradient_blur_px", gradient_blur_px, 0.0, 20.0, "gradient_ncc: Gaussian before the gradients, px");
  JsonReader cf = in.child("cfog");
  cfog.read(cf);
  cf.finish();
  JsonReader f = in.child("features");
  features.features = f.integer("count", features.features, 10, 100000, "orb / sift: keypoints kept per image");
  features.ratio = f.number("ratio", features.ratio, 0.1, 1.0, "orb / sift: Lowe's ratio test, best over second-best distance");
  features.ransac_px = f.number("ransac_px", features.ransac_px, 0.1, 100.0, "orb / sift: homography inlier reprojection error, map px");
  features.min_inliers = f.integer("min_inliers", features.min_inliers, 4, 100000, "orb / sift: inliers a fix needs");
  f.finish();
  JsonReader g = in.child("geometry");
  geometry.read(g);
  g.finish();
  frame_margin_px = in.integer("frame_margin_px", frame_margin_px, 0, 256, "rectified frame = window + 2 margins: the neighbours the window's edge gradients see");
  min_coverage = in.number("min_coverage", min_coverage, 0.0, 1.0, "share of the window the raw frame must cover for registration; below it the frame only carries the flow");
  min_contrast = in.number("min_contrast", min_contrast, 0.0, 128.0, "grey-level standard deviation below which a frame is blank (rejected)");
  max_sensor_gap_s = in.number("max_sensor_gap_s", max_sensor_gap_s, 0.001, 60.0, "attitude and altitude samples must bracket a frame this closely, else it is rejected");
  md_rise_limit = in.number("md_rise_limit", md_rise_limit, 0.0, 1.0, "a local fix whose MD exceeds the median of the recent fixes' MD by more than this is rejected; 0 = off");
  md_history = in.integer("md_history", md_history, 1, 10000, "fixes in that median");
  global_min_psr = in.number("global_min_psr", global_min_psr, 0.0, 1000.0, "correlation PSR a global fix needs besides MD ≤ τ_d");
  heading_search_deg = in.number("heading_search_deg", heading_search_deg, 0.0, 45.0, "a global search also tries the frame turned by up to this many degrees either way (the AHRS heading's error) and corrects the heading of the frames after it; 0 = off (paper)");
  heading_search_step_deg = in.number("heading_search_step_deg", heading_search_step_deg, 0.1, 45.0, "the step of those turns, degrees");
  height_search_percent = in.number("height_search_percent", height_search_percent, 0.0, 60.0, "a failed local search also tries the frame as seen from up to this many percent more or less height above the ground (relief under a barometric altitude) and corrects the height of the frames after it; a height is taken only between two heights tried, so it measures up to half a step short of this; not for a lost track, nor with map.dem; 0 = off (paper)");
  height_search_step_percent = in.number("height_search_step_percent", height_search_step_percent, 1.0, 60.0, "the step of those heights, percent");
  first_fix_height_percent = in.number("first_fix_height_percent", first_fix_height_percent, 0.0, 50.0, "a first fix's failed global search also tries the frame as seen from up to this many percent more or less height above the ground (take-off ground against the ground below; steps of height_search_step_percent); 0 = off (paper)");
  lost_track_height_percent = in.number("lost_track_height_percent", lost_track_height_percent, 0.0, 50.0, "a lost track's failed re-initialisation search also tries the frame as seen from up to this many percent more or less height (steps of height_search_step_percent), and the frames after a height found so take height_search_gain of the way to it; not with map.dem; 0 = off (paper)");
  height_search_gain = in.number("height_search_gain", height_search_gain, 0.05, 1.0, "the share of the way to the height a search found that the frames after it take (one search's height scatters; several average)");
  confirm_lost_fixes = in.boolean("confirm_lost_fixes", confirm_lost_fixes, "a lost track's local fix is published only once the next frame's local search confirms it");
  height_search_every_failures = in.integer("height_search_every_failures", height_search_every_failures, 1, 1000, "after the first failed local search following a fix, the heights are tried again every this many failures");
  gate_sigmas = in.number("gate_sigmas", gate_sigmas, 0.0, 1000.0, "a local fix farther from the prediction than this many combined 1-sigmas is rejected; 0 = off");
  confirm_reinit = in.boolean("confirm_reinit", confirm_reinit, "a re-initialisation stands only if the next frame's local search confirms it; otherwise the track before it continues");
  reinit_jump_md_margin = in.number("reinit_jump_md_margin", reinit_jump_md_margin, -1.0, 1.0, "a re-initialisation beyond the local search's reach must have an MD this much below the track's own place, where the local matcher scores on the global search's MD scale (hop); negative = off");
  reinit_jump_min_psr = in.number("reinit_jump_min_psr", reinit_jump_min_psr, 0.0, 1000.0, "a re-initialisation beyond the local search's reach must have at least this peak-to-sidelobe ratio; 0 = off");
  first_fix_min_psr = in.number("first_fix_min_psr", first_fix_min_psr, 0.0, 1000.0, "a first fix below this peak-to-sidelobe ratio (it is the best of the whole map) is published only once the track registers again half a window from it or a second look finds it again (first_fix_look_again_s); 0 = at once");
  first_fix_look_again_s = in.number("first_fix_look_again_s", first_fix_look_again_s, 0.0, 3600.0, "while a first fix is held (first_fix_min_psr), the whole map is searched again from a frame this many seconds after it, one search after the other: an answer at the held track publishes it, one elsewhere that stands out replaces it; 0 = off");
  reinit_radius_m = in.number("reinit_radius_m", reinit_radius_m, 0.0, 1e7, "a re-initialisation searches within this radius or 3 σ of the track, whichever is wider; 0 = the whole map");
  JsonReader w = in.child("search_worker");
  search_worker.read(w);
  w.finish();
  reinit_after_failures = in.integer("reinit_after_failures", reinit_after_failures, 1, 100000, "failed local searches in a row before a re-initialisation");
  reinit_sigma_m = in.number("reinit_sigma_m", reinit_sigma_m, 0.1, 1e6, "a re-initialisation also when the track's 1-sigma grows past this, m");
  fix_sigma_px = in.number("fix_sigma_px", fix_sigma_px, 0.01, 1000.0, "horizontal 1-sigma of a fix, map px (uncertainty.fix_model fixed, or a matcher that gives no covariance)");
  JsonReader u = in.child("uncertainty");
  uncertainty.read(u);
  u.finish();
  flow_sigma_fraction = in.number("flow_sigma_fraction", flow_sigma_fraction, 0.0, 10.0, "a flow step's 1-sigma as a share of its length");
  flow_sigma_floor_m = in.number("flow_sigma_floor_m", flow_sigma_floor_m, 0.0, 1000.0, "the least 1-sigma a flow step adds, m");
  flow_drift_fraction = in.number("flow_drift_fraction", flow_drift_fraction, 0.0, 10.0, "the flow's systematic error (heading, height scale) as a share of the distance flown since the fix; it adds linearly, not in quadrature");
  flow_drift_from_heights = in.boolean("flow_drift_from_heights", flow_drift_from_heights, "without map.dem, the flow's drift also grows by the relief's share of the height that the heights found from the frames measure (their RMS), times the distance from the fix");
  flow_scale_baseline_m = in.number("flow_scale_baseline_m", flow_scale_baseline_m, 0.0, 10000.0, "... and by the relief's share the flow's scale against the fixes measures, once the flow has moved this far between two fixes of a registering track, m; 0: the heights found alone");
  max_speed_mps = in.number("max_speed_mps", max_speed_mps, 0.1, 1e5, "flow steps faster than this are outliers; also bounds where the vehicle can be after a frame gap");
  max_frame_gap_s = in.number("max_frame_gap_s", max_frame_gap_s, 0.01, 1e6, "no frame for this long: the track is lost and the next frame searches globally");
  JsonReader t = in.child("tracker");
  tracker.max_corners = t.integer("max_corners", tracker.max_corners, 8, 10000, "Shi-Tomasi corners detected when the tracks thin out");
  tracker.detect_scale = t.number("detect_scale", tracker.detect_scale, 0.1, 1.0, "corners are detected on the frame scaled by this");
  tracker.min_tracks = t.integer("min_tracks", tracker.min_tracks, 8, 10000, "fewer surviving tracks: detect again");
  tracker.track_scale = t.number("track_scale", tracker.track_scale, 0.1, 1.0, "Lucas-Kanade runs on the frame scaled by this");
  tracker.lk_window_px = t.integer("lk_window_px", tracker.lk_window_px, 5, 101, "Lucas-Kanade window side, px");
  tracker.lk_levels = t.integer("lk_levels", tracker.lk_levels, 0, 8, "Lucas-Kanade pyramid levels above the finest");
  tracker.lk_backward_levels = t.integer("lk_backward_levels", tracker.lk_backward_levels, 0, 8, "levels of the backward check (0: the finest only, from a fitted similarity)");
  tracker.forward_backward = t.boolean("forward_backward", tracker.forward_backward, "drop tracks that do not come back to their start when tracked backwards");
  t.finish();
}

nlohmann::json LocalizerOptions::to_json() const {
  return {{"motion", motion},
          {"register_frames", register_frames},
          {"matcher", matcher},
          {"ncc_min_score", ncc_min_score},
          {"cfog", cfog.to_json()},
          {"gradient_signal", gradient_signal},
          {"gradient_blur_px", gradient_blur_px},
          {"features",
           {{"count", features.features},
            {"ratio", features.ratio},
            {"ransac_px", features.ransac_px},
            {"min_inliers", features.min_inliers}}},
          {"geometry", geometry.to_json()},
          {"frame_margin_px", frame_margin_px},
          {"min_coverage", min_coverage},
          {"min_contrast", min_contrast},
          {"max_sensor_gap_s", max_sensor_gap_s},
          {"md_rise_limit", md_rise_limit},
          {"md_history", md_history},
          {"global_min_psr", global_min_psr},
          {"heading_search_deg", heading_search_deg},
          {"heading_search_step_deg", heading_search_step_deg},
          {"height_search_percent", height_search_percent},
          {"height_search_step_percent", height_search_step_percent},
          {"first_fix_height_percent", first_fix_height_percent},
          {"lost_track_height_percent", lost_track_height_percent},
          {"height_search_every_failures", height_search_every_failures},
          {"confirm_lost_fixes", confirm_lost_fixes},
          {"height_search_gain", height_search_gain},
          {"gate_sigmas", gate_sigmas},
          {"confirm_reinit", confirm_reinit},
          {"reinit_jump_md_margin", reinit_jump_md_margin},
          {"reinit_jump_min_psr", reinit_jump_min_psr},
          {"first_fix_min_psr", first_fix_min_psr},
          {"first_fix_look_again_s", first_fix_look_again_s},
          {"reinit_radius_m", reinit_radius_m},
          {"search_worker", search_worker.to_json()},
          {"reinit_after_failures", reinit_after_failures},
          {"reinit_sigma_m", reinit_sigma_m},
          {"fix_sigma_px", fix_sigma_px},
          {"uncertainty", uncertainty.to_json()},
          {"flow_sigma_fraction", flow_sigma_fraction},
          {"flow_sigma_floor_m", flow_sigma_floor_m},
          {"flow_drift_fraction", flow_drift_fraction},
          {"flow_drift_from_heights", flow_drift_from_heights},
          {"flow_scale_baseline_m", flow_scale_baseline_m},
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
