#pragma once
#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <array>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/frame/camera_model.hpp"
#include "hopnav/frame/frame_rectifier.hpp"
#include "hopnav/geo/map.hpp"
#include "hopnav/geo/terrain.hpp"
#include "hopnav/localizer/localizer_options.hpp"
#include "hopnav/localizer/global_searcher.hpp"
#include "hopnav/localizer/height_searcher.hpp"
#include "hopnav/localizer/matcher.hpp"
#include "hopnav/localizer/reasons.hpp"
#include "hopnav/localizer/reinit_policy.hpp"
#include "hopnav/localizer/flow_scale.hpp"
#include "hopnav/localizer/relief_drift.hpp"
#include "hopnav/localizer/search_worker.hpp"
#include "hopnav/localizer/sensor_buffer.hpp"
#include "hopnav/localizer/uncertainty.hpp"
#include "hopnav/motion/feature_tracker.hpp"
#include "hopnav/search/registrar.hpp"

namespace hopnav {

enum class TrackState { initialising, registered, predicted, lost };
std::string to_string(TrackState state);

// Where the localiser believes the vehicle is: one value, so that a
// re-initialisation can keep the track it replaces whole.
struct Track {
  TrackState state = TrackState::initialising;
  cv::Point2d position_px;  // the point below the camera, map pixels
  // Horizontal, m^2, on the map's axes (east, south): uncertainty.hpp. The
  // fix's and every flow step's random part.
  cv::Matx22d covariance_m2 = cv::Matx22d::zeros();
  // The flow's systematic error since the fix (1-sigma per axis, m): it
  // grows with the distance flown, not with its square root.
  double drift_m = 0.0;
  int failures = 0;         // local searches failed since the last fix
  // Where the fix was: a scale error of the ground under the track moves it
  // by its share of the distance from the fix, not of the path flown (a
  // strip flown out and back over the same ground comes back), which is the
  // relief's part of the drift (relief_drift.hpp).
  cv::Point2d fixed_px;
  // What the localiser's own tests hold a place to (a height's match within
  // 3 sigma, a jump's reach, the re-initialisation's radius). The relief's
  // drift is not in it: it comes from the heights found, and widening the
  // gate that admits the next height with it let each false height in flat
  // ground admit the next (clean levir-low: 5.3 -> 36.6 m).
  cv::Matx22d total_covariance_m2() const { return covariance_m2 + isotropic_covariance(drift_m); }
  double sigma_m() const { return horizontal_sigma_m(total_covariance_m2()); }
  // What is published: the consumer's gate is told the relief's drift too.
  cv::Matx22d published_covariance_m2(double relief_drift_m) const {
    return covariance_m2 + isotropic_covariance(std::hypot(drift_m, relief_drift_m));
  }
};

struct StageTimes {
  double rectify_ms = 0, flow_ms = 0, search_ms = 0, global_ms = 0, total_ms = 0;
  double cpu_ms = 0;  // CPU time of the threads that worked on the frame (total_ms is wall time)
};

// The localiser's answer to one frame.
struct Estimate {
  std::int64_t t_ns = 0;
  bool accepted = false;       // false: the frame was rejected, see reason
  Reason reason = Reason::none;
  TrackState state = TrackState::initialising;
  bool has_position = false;   // false until the first fix
  SearchLevel level = SearchLevel::none;
  int window_px = 0;           // side of the matched window, map px (0: none matched)
  cv::Point2d map_px;          // the UAV's position (the point below the camera)
  LatLon position;
  double md = 1.0;             // the deciding search's distance (0 best)
  // Its peak-to-sidelobe ratio; NaN when no search ran or the matcher has
  // none (the NCC and feature baselines).
  double psr = std::numeric_limits<double>::quiet_NaN();
  // The horizontal covariance, m^2, (east, north).
  cv::Matx22d covariance_en_m2 = cv::Matx22d::zeros();
  // Its 1-sigma along the least certain direction.
  double sigma_m() const { return horizontal_sigma_m(covariance_en_m2); }
  // The local search's best place for the UAV, refused or not (NaN when it
  // found none) and, when refused, why: what a failed registration looked at.
  cv::Point2d match_px{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  Reason match_refused = Reason::none;
  int evaluated = 0;           // particles scored (HOG)
  int inliers = 0;             // RANSAC inliers (feature baselines)
  int tracks = 0;              // point pairs behind the prediction
  // Times the published track was replaced by a global search's place (or
  // went back from one not confirmed) since the first fix: a consumer that
  // filters the positions resets instead of gating the jump away.
  int resets = 0;
  // A background global search was in flight while this frame was tracked
  // (requested by an earlier frame or this one, not yet applied).
  bool global_search_running = false;
  StageTimes times;
};

// What the first stage makes of a frame, for the second: the frame made to
// look like the map and the optical-flow step since the previous frame. It
// depends only on the frames and sensors, never on where the track is, so
// the next frame's motion can be found while this one is registered.
struct FrameMotion {
  std::int64_t t_ns = 0;
  Reason reject = Reason::none;  // not none: the frame is rejected
  std::vector<Reason> notes;     // counted reasons that do not reject it
  // Centred where the window goes: window_offset_px from the point below the camera.
  RectifiedFrame rectified;
  cv::Point2d window_offset_px;  // map px (east, south)
  double altitude_m = 0.0;       // height above the ground at the frame
  int layout = -1;            // index of the HOG layout whose window the frame covers; -1: none
  bool can_register = false;  // the rectified frame covers a window
  bool gap = false;           // the previous frame is more than max_frame_gap_s old
  double gap_s = 0.0;
  cv::Point2d step_px;        // map pixels (0 without a previous frame)
  double step_sigma_m = 0.0;  // its 1-sigma (kNoFlowSigmaM when the flow failed)
  bool flow_found = false;    // step_px is the flow's (not 0 for want of one)
  int tracks = 0;
  StageTimes times;
  // What the rectification took from the registration stage: the heading
  // turn and the ground's rise (height search) it had found by then. With
  // the stages pipelined a frame apart they may have moved on before this
  // frame is registered; register_motion then rectifies it again from the
  // frame (whose pixels the caller keeps unchanged until then: the pipeline
  // owns each frame until it is registered), its attitude and its height
  // before the rise, so that both modes give the same results. The flow's
  // step is found at the previous frame's height before the rise and scaled
  // by register_motion to the rise there.
  double turn_deg = 0.0;
  double ground_rise_m = 0.0;
  cv::Mat grey;
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
  double height_above_terrain_m = 0.0;           // this frame's, before the rise
  double previous_height_above_terrain_m = 0.0;  // the step's, before the rise
};

// HOP as one object: raw frame + attitude + altitude in, geo-position out.
// Feed sensors in time order through feed_attitude/feed_altitude and frames
// through feed_image; attitude and altitude are interpolated to the frame's
// time. Deterministic: the same inputs give the same outputs. Bad input is
// rejected with a reason and counted; it never changes the state.
// feed_image is two stages: motion() (validation, rectification, optical
// flow; owns the tracker and the sensor buffers) then register_motion() (the
// search and the track). LocalizerPipeline may run them on two threads, one
// frame apart: motion() of frame k+1 alongside register_motion() of frame k,
// with the same results as in turn. Sensors are fed on motion()'s thread;
// rejected() may be read from any thread. Global searches run as
// localizer.search_worker says: inline, or in the background (on their own
// thread between start_search_thread and stop_search_thread, else
// deterministically on the registration thread; the same results in both).
class Localizer {
 public:
  // Configured by config.localizer (the method), config.camera (the frames'
  // intrinsics) and the registration sections.
  // `terrain`: map.dem's heights above the altitude input's zero
  // (load_map_terrain); null: flat ground, the altitude input is the height.
  Localizer(const Map& map, const HopConfig& config, std::shared_ptr<const Terrain> terrain = nullptr);
  // The matchers refer to registrars it owns: not copyable or movable.
  Localizer(const Localizer&) = delete;
  Localizer& operator=(const Localizer&) = delete;

  bool feed_attitude(std::int64_t t_ns, const Eigen::Quaterniond& attitude, const Eigen::Vector3d& body_rates);
  bool feed_altitude(std::int64_t t_ns, double altitude_m);
  Estimate feed_image(std::int64_t t_ns, const cv::Mat& grey);
  FrameMotion motion(std::int64_t t_ns, const cv::Mat& grey);
  Estimate register_motion(const FrameMotion& m);

  // Background global searches on a thread of their own (no-op inline).
  void start_search_thread();
  void stop_search_thread();

  // Runs every layout's local search once on a cut-out of the map, changing
  // no state, so that the calling thread's heap holds the search's buffers
  // before the first frame needs them. Called by a registration thread as it
  // starts: the first search in a fresh thread first-touches its buffers page
  // by page (23 ms against 4-6 ms after, on the first fix of the latency
  // benchmark's 1280 x 960 frames).
  void warm_up();

  // Counts by reason name, so far (a copy: the stages count from their threads).
  std::map<std::string, int> rejected() const;
  TrackState state() const { return track_.state; }

 private:
  // One HOG layout and what matches with it (MatcherLayout), with the MDs of
  // its last fixes.
  struct Layout : MatcherLayout {
    std::deque<double> recent_md;
  };
  // A frame as the searches see it: the rectified image, centred on the
  // window, its layout, and where the vehicle is relative to the window.
  struct FrameView {
    const RectifiedFrame& frame;
    Layout& layout;
    cv::Point2d offset_px;  // window centre minus the point below the camera
    double altitude_m;      // height above the ground at the frame
  };
  // A fix: the vehicle's place and its covariance.
  struct Fix {
    cv::Point2d position_px;
    cv::Matx22d covariance_m2;
    double turn_deg = 0.0;  // the heading turn a global search found it with (heading_search_deg)
    double ground_rise_m = 0.0;  // ... and the ground's rise its height scale found (first_fix_height_percent)
    double rectified_height_m = 0.0;  // the height the frame was rectified at when ground_rise_m was found
  };
  // What the local search of one frame found near the track.
  struct NearTrack {
    bool fixed = false;
    Fix fix;
    cv::Point2d track_px;         // the track's prediction it searched around
    bool searched = false;        // a local search ran around track_px
    bool lost = false;            // the track was lost: no local search ran
    double md = 1.0;              // the best MD it found (fix or not)
    bool md_comparable = false;   // ... on the global search's MD scale
  };
  // A re-initialisation, or a lost track's local fix, waiting for the next
  // frame to confirm it, and the track it replaced.
  struct Fallback {
    Track track;
    bool jump = false;  // it lies beyond the local search's reach of the track
    bool lost_fix = false;  // a lost track's local fix (no reset when confirmed)
  };
  // A background global search since its frame: the flow flown since (a
  // track from the origin), and its result once collected.
  struct PendingSearch {
    Track flown;
    std::optional<GlobalSearchResult> result;
    bool second_look = false;  // a held first fix's (first_fix_look_again_s), not a re-initialisation
  };

  void count(Reason reason);
  // What a global search's result says, whatever schedule ran it: why it
  // was refused, or that the matched level vouched for its peak.
  void count_global(const GlobalSearchResult& r);
  Estimate reject(Estimate e, Reason reason);
  FrameMotion reject_motion(FrameMotion m, Reason reason) const;

  // The stages of register_motion.
  void lose_track_over_gap(double gap_s);
  void carry_by_flow(const FrameMotion& m);
  void first_fix(FrameView& view, const FrameMotion& m, Estimate& e);
  void register_on_track(FrameView& view, const FrameMotion& m, Estimate& e);
  NearTrack search_near_track(FrameView& view, const FrameMotion& m, Estimate& e);
  bool needs_reinit(const NearTrack& near) const;
  // The frame at other heights above the ground around the track, after its
  // local search at the height it came with failed (height_search_percent).
  bool height_search_due(const FrameView& view, const NearTrack& near) const;
  // The rise of the ground a global search's height scale implies (0 with map.dem).
  double ground_rise_found_m(const FrameView& view, const GlobalSearchResult& r) const;
  // `copy`: the request outlives the frame (background schedule).
  HeightSearchRequest height_request(const FrameView& view, const FrameMotion& m, const Estimate& e, bool copy);
  // A height search's fix (for its frame), the ground's rise it found taken
  // for the frames after it.
  std::optional<Fix> take_height(const HeightSearchResult& r);
  // The background schedule's: the previous frame's height search, applied
  // before this frame is registered.
  void collect_height(const FrameMotion& m);
  bool reinitialise(FrameView& view, const FrameMotion& m, const NearTrack& near, Estimate& e);

  // The background schedule's stages.
  void request_global(const FrameView& view, const FrameMotion& m, cv::Point2d near, double radius_m);
  void collect_global(const FrameMotion& m, Estimate& e);
  void cancel_global();
  // The collected result's place, moved by the flow to this frame, if a
  // local match here confirms it (and, while tracking, the reinit policy
  // takes it).
  bool apply_first_fix(FrameView& view, Estimate& e);
  // The relief's part of a track's drift (flow_drift_from_heights): the
  // relief's share found so far times the distance from the track's fix.
  double relief_drift_m(const Track& track) const;
  // Takes a first fix at frame time t_ns; one whose peak does not stand out
  // by first_fix_min_psr is held unpublished (first_fix_not_distinct) until
  // the track registers again on other ground or a second look agrees.
  void take_first_fix(const Fix& fix, double psr, std::int64_t t_ns);
  // A global peak's PSR that needs no confirmation to be published as a
  // first fix (first_fix_min_psr), or none given (a matcher without a PSR).
  bool stands_out(double psr) const;
  // Publishes a held first fix's track once a fix confirms it: any fix at
  // `fix_px` half a window or more from it (other ground), or a global one
  // of `psr` at least first_fix_min_psr (negative: a local fix).
  void confirm_held_first_fix(cv::Point2d fix_px, int window_px, double psr);
  // A held first fix's second look at the whole map (first_fix_look_again_s):
  // requested, collected and judged after the frame's own searches.
  void look_again(FrameView& view, const FrameMotion& m, Estimate& e);
  // The second look's answer at answer_px (covariance with the flow since its
  // frame) against the held track: the same place (within the local search's
  // reach and 3 combined 1-sigmas) publishes the track; true
  // when the answer lies elsewhere and stands out (replace the first fix).
  bool second_look_replaces(cv::Point2d answer_px, const cv::Matx22d& covariance_m2, double psr);
  // Cancels a pending re-initialisation (the track found itself), not a
  // held first fix's second look.
  void cancel_reinit();
  bool apply_reinit(FrameView& view, const NearTrack& near, Estimate& e);
  std::optional<Fix> confirm_global(FrameView& view, const GlobalSearchResult& r, const Track& flown, Estimate& e);
  bool background() const { return options_.search_worker.schedule == "background"; }
  double reinit_radius_m(const Track& track) const;
  // A global fix at fix_px (MD md, PSR psr) as the re-initialisation policy judges it.
  ReinitCandidate reinit_candidate(cv::Point2d fix_px, double md, double psr, const NearTrack& near) const;
  // Counts a refused verdict by its reason; true when refused.
  bool refuses(ReinitVerdict verdict);

  // One local match with the localiser's own tests on top (MD rise, gate).
  bool match_near(FrameView& view, const Track& track, Estimate& e, Fix* fix);
  // Global search (radius_m 0: the whole map) with the PSR test, timed.
  bool global_fix(FrameView& view, const FrameMotion& m, cv::Point2d near, double radius_m, Estimate& e, Fix* fix);
  GlobalSearchRequest global_request(const FrameView& view, const FrameMotion& m, cv::Point2d near, double radius_m,
                                     bool copy);
  // The covariance of a fix from its match.
  cv::Matx22d fix_covariance(const FrameView& view, const LocalMatch& match) const;

  // A track moved by one flow step, its covariance grown by the step's.
  void carry(Track& track, const FrameMotion& m) const;
  void grow(Track& track, double step_sigma_m, double step_m) const;
  // `continues_track`: a local fix of a track that kept registering (the
  // flow's scale is measured across such fixes; any other fix restarts it).
  void mark_fixed(const Fix& fix, bool continues_track = false);
  // The flow's scale against a continuing track's fix at `fix_px`, as a
  // share of the relief for the published drift.
  void measure_flow_scale(cv::Point2d fix_px);
  // A fix at position_px (its covariance) within `sigmas` of the track's prediction.
  bool within_sigmas(const Track& track, cv::Point2d position_px, const cv::Matx22d& covariance_m2, double sigmas) const;
  static bool md_rose(const Layout& layout, double md, const LocalizerOptions& options);
  void remember_md(Layout& layout, double md) const;
  void describe(Estimate& e, const Track& track) const;

  // The height above the ground under the frame's footprint: the altitude
  // input minus the terrain there (map.dem), around where the track last was;
  // before the height search's rise and the 1 m floor.
  double height_above_terrain(double altitude_m) const;
  // The frame rectified with the turn and rise found so far (motion stage,
  // and again by the registration stage when they moved on since).
  void rectify(FrameMotion& m) const;
  // The frame as if its motion stage had run after the previous frame's
  // registration: rectified again if the turn or rise moved on, the flow's
  // step scaled to the rise.
  FrameMotion brought_up_to_date(const FrameMotion& m) const;

  std::shared_ptr<const Terrain> terrain_;  // heights above the altitude's zero (map.dem), or null
  const Map& map_;
  HopConfig config_;
  LocalizerOptions options_;
  CameraOptions camera_;
  std::vector<HogOptions> hog_layouts_;          // largest window first
  // The map's levels CFOG matches on and their cubes, kept for the local
  // searches of every layout (null unless the matcher is cfog).
  std::shared_ptr<CfogMapLevels> map_levels_;
  std::vector<std::unique_ptr<Layout>> layouts_;  // one per hog_layouts_ entry
  SearchWorker searches_;  // the global searches, on registrars of their own
  HeightWorker heights_;   // the height searches, on matchers of their own
  FeatureTracker tracker_;
  AttitudeBuffer attitude_;
  ScalarBuffer altitude_;
  mutable std::mutex counts_mutex_;
  // The turn the last global fix found between the rectified frames and the
  // map (the AHRS heading's error): applied to every frame's rectification
  // by the motion stage, set by the registration stage.
  std::atomic<double> heading_turn_deg_{0.0};
  // How far the ground under the frames lies above what the altitude input
  // (and map.dem) make of it, as the last height search found: taken off the
  // height of every frame by the motion stage, set by the registration stage.
  std::atomic<double> ground_rise_m_{0.0};
  // Where the registration stage last put the vehicle (local metres): the
  // motion stage reads terrain_ there, a frame or two behind when pipelined.
  mutable std::mutex probe_mutex_;
  std::optional<cv::Point2d> terrain_probe_en_;
  std::array<int, kReasonCount> counts_{};

  // The motion stage's own state.
  std::int64_t last_frame_ns_ = -1;
  bool have_previous_ = false;
  AttitudeReading previous_attitude_;
  double previous_height_above_terrain_m_ = 0.0;

  // The registration stage's.
  Track track_;
  std::optional<Fallback> fallback_;
  std::optional<PendingSearch> pending_;  // background schedule
  std::uint64_t next_search_id_ = 1;
  FixScatter scatter_;  // of the fixes, from their innovations
  ReliefDrift relief_drift_;  // the relief's share of the height, from the heights found
  FlowScale flow_scale_;      // ... and from the flow's scale against the fixes (no DEM)
  cv::Point2d odometry_px_;   // the sum of the flow's steps, for FlowScale
  int resets_ = 0;      // Estimate::resets
  // Since the last fix every frame's flow carried the track (no frame gap),
  // so even a lost track is a place to fall back to.
  bool held_by_flow_ = false;
  // A first fix whose peak did not stand out of the map (first_fix_min_psr),
  // where the track started: the track runs but is not published until it
  // registers again on other ground or a second look at the whole map finds
  // it again. The frames of a hover see the ground the fix was found on and
  // confirm nothing.
  std::optional<cv::Point2d> held_first_fix_px_;
  std::int64_t next_second_look_ns_ = 0;  // sensor time from which a held first fix's second look is due
};

}  // namespace hopnav
