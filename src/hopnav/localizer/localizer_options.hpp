#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopnav/features/cfog.hpp"
#include "hopnav/localizer/matching_geometry.hpp"
#include "hopnav/localizer/search_worker_options.hpp"
#include "hopnav/localizer/uncertainty.hpp"
#include "hopnav/motion/feature_tracker.hpp"
#include "hopnav/search/feature_search.hpp"

namespace hopnav {
class JsonReader;

// How the localiser turns frames into positions (the registration itself is
// configured by HopConfig's hog/search/global).
struct LocalizerOptions {
  // Inter-frame translation: "homography" or "motion_field" (the paper's
  // two), or "none" (search around the last position: the paper's ablation).
  std::string motion = "homography";
  bool register_frames = true;      // false: optical flow only (dead reckoning)
  // "hop": HOG particle search; "ncc": matchTemplate of grey levels in the
  // coarse square (the baseline); "gradient_ncc": the same on the gradient
  // signal below (a descriptor candidate: edges, not brightness; README,
  // "Descriptor study"); "orb" / "sift": keypoints + RANSAC homography (the
  // feature baseline of the side-by-side benchmark, `features` below).
  std::string matcher = "hop";
  double ncc_min_score = 0.3;
  CfogOptions cfog;                 // matcher "cfog"
  std::string gradient_signal = "orientation";  // correlation_signal.hpp
  double gradient_blur_px = 2.0;
  FeatureSearchOptions features;    // matcher "orb"/"sift" (its detector follows the matcher)
  MatchingGeometryOptions geometry;  // the window and layout, chosen per frame
  int frame_margin_px = 8;          // rectified frame = largest window + 2 margin
  // Share of the matched window the raw frame must cover for registration
  // (below it the frame only carries the flow): at 80 m a 640 x 480 frame
  // holds a 61 m window at every yaw only to about 93 %.
  double min_coverage = 0.9;
  double min_contrast = 2.0;        // grey-level std below which a frame is blank
  double max_sensor_gap_s = 0.25;   // attitude/altitude must bracket the frame this closely
  // A local fix is also rejected when its MD exceeds the median MD of the
  // last fixes by more than this (0: off). MD's level drifts with the scene
  // and the map's age (0.06-0.32 along the demo flight), but it jumps when the
  // search square no longer holds the true place (0.30 -> 0.67-0.80 after a
  // kidnapping on the demo data), which a fixed tau_d = 0.75 misses.
  double md_rise_limit = 0.25;
  int md_history = 15;
  // A global fix needs MD <= tau_d and a correlation PSR at least this high:
  // on two-date LEVIR crops right places scored 4-9, wrong ones 2.8-3.5.
  double global_min_psr = 4.0;
  // An AHRS's heading is off by degrees (magnetometer), which turns the
  // rectified frame against the map: a global search also tries the frame
  // turned by every multiple of heading_search_step_deg up to
  // heading_search_deg either way, keeps the best verified, and the frames
  // after it are rectified with the heading correction it found until the
  // next global fix. The flow's steps keep the attitude's heading: turned by
  // the correction too, the track drifted further (levir-2date 5.47 -> 7.02 m;
  // the AHRS error wanders off a turn found once: docs/evaluation.md, "The
  // flow's own errors"). 0: off (the paper).
  double heading_search_deg = 0.0;
  double heading_search_step_deg = 2.0;
  // A barometric altitude is the height above the take-off ground, not above
  // the ground under the frame: over unknown relief (no map.dem) the
  // rectified frame's scale is off by the relief's share of the height. A local search that fails also tries the frame as seen from
  // every multiple of height_search_step_percent up to height_search_percent
  // more or less height; a match found so is kept only where a neighbouring
  // height's peak agrees, and the frames after it (rectification and flow)
  // take height_search_gain of the way to the height it found (refined
  // between its neighbours): one search's height scatters (levir-low: half
  // within 3 % of the truth, a third 10-14 % off), several average. Tried on the first failure after a fix
  // and every height_search_every_failures after it; never with map.dem.
  // 0: off (the paper).
  double height_search_percent = 0.0;
  double height_search_step_percent = 10.0;
  // Before the first fix the ground under the vehicle is unknown (with
  // map.dem too: the map's mean ground stands for it), so the height above it
  // is off by the relief between take-off and there: levir-hills seed 2 took
  // off from a hilltop, flew up to 30 % higher above the valleys than its
  // barometer said, and its global searches found no place in 272 s. A first
  // fix's global search that fails also tries the frame as seen from every
  // multiple of height_search_step_percent up to this many percent more or
  // less height (unturned; kept only where another trial's peak agrees), and
  // the frames after it are rectified at the height found (without map.dem).
  // 0: off (the paper).
  double first_fix_height_percent = 0.0;
  // A lost track's flow carries it at the height it last had, and over
  // relief the frames' scale drifts off with the ground: its
  // re-initialisation's global search that fails also tries the frame at
  // every multiple of height_search_step_percent up to this many percent
  // (as a first fix's; not with map.dem, whose ground is known), and the
  // frames after a height found so take height_search_gain of the way to it.
  // 0: off (the paper).
  double lost_track_height_percent = 0.0;
  int height_search_every_failures = 5;
  double height_search_gain = 0.5;
  // A local fix farther from the flow's prediction than this many combined
  // 1-sigmas is rejected (0: off; never with motion "none", whose prediction
  // carries no motion).
  double gate_sigmas = 0.0;
  // A re-initialisation (global fix while tracking) stands only if the next
  // frame's local search confirms it; otherwise the track from before it
  // continues. Wrong global peaks (cloud, pasture) then cost one frame.
  bool confirm_reinit = true;
  // A re-initialisation that jumps beyond the local search's reach of a
  // track the flow still holds must match the frame better than the track's
  // own place does: its MD at least this much below the best MD this frame's
  // local search found near the track (negative: no such test). Measured on
  // the 250 Mpx mosaic flight, wrong peaks 0.7-1.3 km off scored 0.01-0.16
  // below the track's place in a two-date patch (0.54-0.70 vs 0.62-0.71);
  // the right place after the demo's 500 m kidnapping 0.44 below (0.28 vs 0.72).
  double reinit_jump_md_margin = 0.2;
  // A re-initialisation beyond the local search's reach of the track must
  // have a peak-to-sidelobe ratio of at least this (0: no such test). A jump
  // is the best of ~10^6 places (a kilometre's radius at the global search's
  // resolution) where a local fix is the best of ~10^3: the highest of N
  // sidelobes of unit spread lies near sqrt(2 ln N) above their mean, 5.3
  // against 3.7, so the local test's PSR 4 (cfog.min_psr) scales to ~6. On
  // the six standard flights and five seeds more, every wrong jump candidate
  // (one 10 m off, the rest 100-570 m) scored 3.0-5.1, the right ones
  // 5.4-18.8 (levir-2date seed 3's, which the MD margin above had all
  // refused: across dates a right place's CFOG score is no better than a
  // wrong track's).
  double reinit_jump_min_psr = 6.0;
  // A first fix is a jump from nowhere: the best of the whole map, with no
  // track to hold it against and, in a hover before take-off, no next frame
  // that sees other ground to confirm it. One whose peak-to-sidelobe ratio
  // is below this (the jump's, for the same reason) starts the track but is
  // not published until the track registers again half a window or more
  // from it, or a global fix that stands out comes (0: published at once).
  // levir-2date seed 3 with its DEM published a first fix 467 m off at
  // PSR 4.1 (score 0.066, a 96-px window) that the next frames of the
  // take-off hover, seeing the same ground, confirmed, and flew on it for
  // 95 s; refusing such fixes instead delayed levir-low's and levir-hills'
  // right first fixes (PSR 4-6) by 25-137 s.
  double first_fix_min_psr = 6.0;
  // While such a first fix is held, the whole map is searched again from a
  // frame this many seconds after it (frames that differ from the fix's),
  // one search after the other as for the first fix: an answer at the held
  // track's place (within the local search's reach and 3 combined 1-sigmas)
  // publishes it, one elsewhere that stands out (first_fix_min_psr) replaces
  // it, and the held track is not re-initialised around itself. A slow
  // flight takes long to reach other ground (the low-altitude
  // shared-scenario test: 10 s) and one over woodland longer (levir-2date:
  // 90 s). 0: no second look, other ground only.
  double first_fix_look_again_s = 2.0;
  // Re-initialisation searches within this radius of the track, or three
  // 1-sigmas if wider (0: the whole map). A global peak kilometres away from a
  // track the flow still holds is far likelier wrong than a kidnapping.
  double reinit_radius_m = 1000.0;
  SearchWorkerOptions search_worker;  // when global searches run and count
  int reinit_after_failures = 3;    // consecutive outliers before a global search
  // A lost track's local fix is published only once the next frame's local
  // search confirms it (false: at once, as the paper's loop takes any fix).
  bool confirm_lost_fixes = false;
  double reinit_sigma_m = 40.0;     // ... or a prediction this uncertain
  double fix_sigma_px = 1.0;        // 1-sigma of a registered fix, map px, where its match gives none
  UncertaintyOptions uncertainty;   // the covariance of fixes
  // The prediction's covariance grows by each flow step's random error (this
  // share of the step, and at least the floor per frame, in quadrature) ...
  double flow_sigma_fraction = 0.05;
  double flow_sigma_floor_m = 0.05;
  // ... and by its systematic error, this share of the distance flown since
  // the fix: a heading error of an AHRS (1-2 degrees: 2-3 %) and a height
  // error of a barometer (1 m in 50-100 m: 1-2 %) scale and turn every step
  // alike. The paper's own flight drifted 10 % by flow alone.
  double flow_drift_fraction = 0.03;
  // ... and, without map.dem, by the relief's share of the height as the
  // heights found from the frames measure it (relief_drift.hpp), times the
  // distance from the fix, in quadrature with the rest.
  bool flow_drift_from_heights = false;
  // ... and by the relief's share as the flow's scale against the fixes
  // measures it (flow_scale.hpp), once the flow has moved this far between
  // two fixes of a track that kept registering, m (0: the heights found
  // alone). Only the published covariance: no position changes.
  double flow_scale_baseline_m = 0.0;
  // A flow translation faster than this is an outlier (e.g. the homography
  // across a 180-degree turn between frames) and is not used.
  double max_speed_mps = 150.0;
  // Frames that stop for longer than this (camera or link down) end the
  // track: the next frame re-initialises by global search, since neither the
  // flow across the gap nor a search square around the old place can be
  // trusted. The node also reports "lost" while no frame has come for this long.
  double max_frame_gap_s = 5.0;
  TrackerOptions tracker;

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
