#include "hopnav/localizer/localizer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/cpu_time.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/localizer/cfog_map_levels.hpp"
#include "hopnav/frame/frame_rectifier.hpp"
#include "hopnav/localizer/reinit_policy.hpp"
#include "hopnav/motion/translation.hpp"
#include "hopnav/search/parabola.hpp"
#include "hopnav/core/statistics.hpp"
#include "hopnav/core/units.hpp"

namespace hopnav {
namespace {
// Sensor readings kept for interpolation: a few seconds at IMU rates.
constexpr size_t kSensorCapacity = 1000;
// Never closer to the ground than this (a DEM above the vehicle is wrong).
constexpr double kMinHeightM = 1.0;
// Without a usable flow estimate the prediction's 1-sigma grows by this.
constexpr double kNoFlowSigmaM = 5.0;
// Frames whose grey levels are nearly all at one end are saturated or black.
constexpr double kSaturatedFraction = 0.95;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
// A global fix is searched within this many of the track's 1-sigmas (or the
// configured radius, whichever is wider); beyond them it is a jump.
constexpr double kRadiusSigmas = 3.0;
// A first fix's height trials stop at this share of the barometric height
// (the frame's ground magnified no more than twice).
constexpr double kMinGlobalHeightScale = 0.5;
// The MD history is trusted for the rise test from this many fixes.
constexpr size_t kMinMdHistory = 5;

// The levels the layouts' CFOG windows are matched on, each with its cube's
// tile cache (when the options give it memory): the searches near the track
// overlap from frame to frame; the global searches' verifications are
// scattered over the map and cube only their squares. Null unless the
// matcher is CFOG.
std::shared_ptr<CfogMapLevels> map_levels(const Map& map, const LocalizerOptions& options,
                                          const std::vector<HogOptions>& layouts) {
  return options.matcher == "cfog" ? CfogMapLevels::for_layouts(map, options.cfog, layouts) : nullptr;
}

// A height search is applied by the frame after the one that failed (the
// ground changes little in one frame), on the global searches' thread
// priority.
// A search's frame: a background search outlives the frame's motion, so it
// gets its own copy; one on the frame's own thread shares its pixels.
RectifiedFrame request_frame(const RectifiedFrame& frame, bool copy) {
  return copy ? RectifiedFrame{frame.image.clone(), frame.covered.clone()} : frame;
}

SearchWorkerOptions height_worker_options(SearchWorkerOptions options) {
  options.apply_after_s = 0.0;
  return options;
}
}  // namespace

std::string to_string(TrackState s) {
  switch (s) {
    case TrackState::initialising: return "initialising";
    case TrackState::registered: return "registered";
    case TrackState::predicted: return "predicted";
    case TrackState::lost: return "lost";
  }
  return "lost";
}

Localizer::Localizer(const Map& map, const HopConfig& config, std::shared_ptr<const Terrain> terrain)
    : terrain_(std::move(terrain)),
      map_(map),
      config_(config),
      options_(config.localizer),
      camera_(config.camera),
      hog_layouts_(matching_layouts(config.hog, config.localizer.geometry)),
      map_levels_(map_levels(map, config.localizer, hog_layouts_)),
      searches_(std::make_unique<GlobalSearcher>(map, config, hog_layouts_,
                                                 map_levels_ ? map_levels_->without_cubes() : nullptr),
                config.localizer.search_worker),
      heights_(std::make_unique<HeightSearcher>(map, config, hog_layouts_, map_levels_),
               height_worker_options(config.localizer.search_worker)),
      tracker_(config.localizer.tracker),
      attitude_(kSensorCapacity),
      altitude_(kSensorCapacity),
      scatter_(config.localizer.uncertainty),
      // With a DEM the ground under the footprint is known.
      flow_scale_(terrain_ ? 0.0 : config.localizer.flow_scale_baseline_m) {
  // Every layout's HOG tiles are built when a frame first needs them. The
  // global searches have registrars of their own (GlobalSearcher).
  for (const HogOptions& hog : hog_layouts_) {
    auto layout = std::make_unique<Layout>();
    // The registrar and matcher are on the heap: moved, the matcher still refers to its registrar.
    static_cast<MatcherLayout&>(*layout) = std::move(*make_matcher_layout(map, config, hog, map_levels_));
    layouts_.push_back(std::move(layout));
  }
  if (map_levels_) {
    // Threaded: the frame due to apply an answer confirms it by a local match there,
    // on ground whose map tiles no track has made: the maker makes them
    // while the answer waits for its frame (apply_after_s).
    const int side = hog_layouts_.front().window + config_.search.coarse_side + 2 * options_.frame_margin_px;
    searches_.on_found([levels = map_levels_, side](const GlobalSearchResult& r) {
      if (!r.fixed) return;
      levels->prefetch(cv::Rect(static_cast<int>(std::lround(r.position_px.x)) - side / 2,
                               static_cast<int>(std::lround(r.position_px.y)) - side / 2, side, side));
    });
  }
}

bool Localizer::feed_attitude(std::int64_t t_ns, const Eigen::Quaterniond& q, const Eigen::Vector3d& rates) {
  const double norm = q.norm();
  if (!q.coeffs().allFinite() || !rates.allFinite() || std::abs(norm - 1.0) > 0.1) {
    count(Reason::attitude_invalid);
    return false;
  }
  if (!attitude_.push({t_ns, q.normalized(), rates})) {
    count(Reason::attitude_out_of_order);
    return false;
  }
  return true;
}

bool Localizer::feed_altitude(std::int64_t t_ns, double altitude_m) {
  if (!std::isfinite(altitude_m) || altitude_m <= 0.0) {
    count(Reason::altitude_invalid);
    return false;
  }
  if (!altitude_.push(t_ns, altitude_m)) {
    count(Reason::altitude_out_of_order);
    return false;
  }
  return true;
}

void Localizer::count(Reason reason) {
  const std::lock_guard<std::mutex> lock(counts_mutex_);
  ++counts_[static_cast<size_t>(reason)];
}

std::map<std::string, int> Localizer::rejected() const {
  const std::lock_guard<std::mutex> lock(counts_mutex_);
  std::map<std::string, int> out;
  for (Reason r : all_reasons()) {
    if (const int n = counts_[static_cast<size_t>(r)]) out[name_of(r)] = n;
  }
  return out;
}

void Localizer::count_global(const GlobalSearchResult& r) {
  if (r.reason != Reason::none) count(r.reason);
  if (r.fixed && r.match.by_levels_agreeing) count(Reason::global_peak_vouched_by_matched_level);
}

Estimate Localizer::reject(Estimate e, Reason reason) {
  count(reason);
  e.accepted = false;
  e.reason = reason;
  describe(e, track_);
  return e;
}

void Localizer::describe(Estimate& e, const Track& track) const {
  // A held first fix's track is not published: as far as anyone reading
  // the estimates knows, the first fix has not come yet.
  e.state = held_first_fix_px_ ? TrackState::initialising : track.state;
  e.has_position = e.state != TrackState::initialising;
  if (e.has_position) {
    e.map_px = track.position_px;
    e.position = map_.pixel_to_latlon(track.position_px);
  }
  e.covariance_en_m2 = east_north(track.published_covariance_m2(relief_drift_m(track)));
}

double Localizer::relief_drift_m(const Track& track) const {
  if (!options_.flow_drift_from_heights) return 0.0;
  return relief_drift_.fraction() * cv::norm(track.position_px - track.fixed_px) / map_.px_per_m();
}

void Localizer::grow(Track& track, double step_sigma_m, double step_m) const {
  track.covariance_m2 += isotropic_covariance(std::hypot(step_sigma_m, options_.flow_sigma_floor_m));
  track.drift_m += options_.flow_drift_fraction * step_m;
}

void Localizer::carry(Track& track, const FrameMotion& m) const {
  track.position_px += m.step_px;
  grow(track, m.step_sigma_m, cv::norm(m.step_px) / map_.px_per_m());
}

cv::Matx22d Localizer::fix_covariance(const FrameView& view, const LocalMatch& match) const {
  FixErrorSources sources;
  sources.scatter_sigma_m = scatter_.sigma_m();
  sources.match_px2 = match.covariance_px2;
  sources.score_margin = match.score_margin;
  sources.altitude_m = view.altitude_m;
  sources.georeference_sigma_m = config_.map.georeference_sigma_m;
  return fix_covariance_m2(sources, map_.px_per_m(), options_.uncertainty, options_.fix_sigma_px);
}

void Localizer::mark_fixed(const Fix& fix, bool continues_track) {
  if (!continues_track) flow_scale_.reset();
  track_ = Track{TrackState::registered, fix.position_px, fix.covariance_m2, 0.0, 0, fix.position_px};
  heights_.cancel();  // a height search of the track before it no longer applies
  // The frames after it are rectified with the heading the fix found.
  if (fix.turn_deg != 0.0) heading_turn_deg_ = heading_turn_deg_ + fix.turn_deg;
  // ... and the height above the ground it found.
  if (fix.ground_rise_m != 0.0) {
    relief_drift_.add(fix.ground_rise_m, fix.rectified_height_m);
    ground_rise_m_ = ground_rise_m_ + fix.ground_rise_m;
  }
  held_by_flow_ = true;
}

void Localizer::measure_flow_scale(cv::Point2d fix_px) {
  const double m_per_px = 1.0 / map_.px_per_m();
  const std::optional<FlowScale::Measurement> m = flow_scale_.on_fix(fix_px * m_per_px, odometry_px_ * m_per_px);
  const std::optional<double> scatter_m = scatter_.sigma_m();
  if (!m || !scatter_m) return;
  // Two fixes' scatter along the flown line, over its length: what the
  // share measures of the fixes rather than of the ground.
  const double noise = 2.0 * *scatter_m * *scatter_m / (m->flown_m * m->flown_m);
  relief_drift_.add_share(1.0 - m->scale, noise);
}

bool Localizer::within_sigmas(const Track& track, cv::Point2d position_px, const cv::Matx22d& covariance_m2,
                              double sigmas) const {
  const cv::Point2d off_m = (position_px - track.position_px) * (1.0 / map_.px_per_m());
  return hopnav::within_sigmas(off_m, track.total_covariance_m2() + covariance_m2, sigmas);
}

bool Localizer::md_rose(const Layout& layout, double md, const LocalizerOptions& options) {
  const std::deque<double>& recent = layout.recent_md;
  if (options.md_rise_limit <= 0.0 || recent.size() < kMinMdHistory) return false;
  return md > median(std::vector<double>(recent.begin(), recent.end())) + options.md_rise_limit;
}

void Localizer::remember_md(Layout& layout, double md) const {
  layout.recent_md.push_back(md);
  while (static_cast<int>(layout.recent_md.size()) > options_.md_history) layout.recent_md.pop_front();
}

// Positions in and out are the vehicle's (below the camera); the matchers see
// the window's centre, offset_px from it.
bool Localizer::match_near(FrameView& view, const Track& track, Estimate& e, Fix* fix) {
  const cv::Point2d predicted = track.position_px;
  Matcher& matcher = *view.layout.matcher;
  const LocalMatch r = matcher.match_near(view.frame, predicted + view.offset_px);
  e.level = r.level;
  e.window_px = view.layout.config.hog.window;
  e.md = r.md;
  e.psr = r.psr;
  e.evaluated = r.evaluated;
  e.inliers = r.inliers;
  e.match_refused = r.refused;
  e.match_px = vehicle_at(r, view.offset_px);
  // A lost track's square may not hold the truth at all, and there an
  // indistinct peak is a draw, whatever a second descriptor says: on the
  // crops that could not hold it, the second opinion let 1.7 % pass against
  // CFOG's own 1.4 %.
  if (r.fixed && r.by_second_opinion && track.state == TrackState::lost) {
    e.match_refused = Reason::registration_match_not_distinct;
    count(Reason::registration_match_not_distinct);
    return false;
  }
  if (!r.fixed) {
    if (r.refused != Reason::none) count(r.refused);
    return false;
  }
  const cv::Point2d position = e.match_px;
  const cv::Matx22d covariance = fix_covariance(view, r);
  // The baselines are held only to what their own matcher confirms; HOP's
  // fixes also to the MD history and the flow's prediction.
  if (matcher.on_global_md_scale()) {
    if (md_rose(view.layout, r.md, options_)) {
      count(Reason::registration_md_rise);
      return false;
    }
    if (options_.gate_sigmas > 0.0 && options_.motion != "none" &&
        !within_sigmas(track, position, covariance, options_.gate_sigmas)) {
      count(Reason::registration_inconsistent_with_prediction);
      return false;
    }
    remember_md(view.layout, r.md);
  }
  *fix = Fix{position, covariance};
  return true;
}

GlobalSearchRequest Localizer::global_request(const FrameView& view, const FrameMotion& m, cv::Point2d near,
                                              double radius_m, bool copy) {
  GlobalSearchRequest request;
  request.id = next_search_id_++;
  request.t_ns = m.t_ns;
  request.frame = request_frame(view.frame, copy);
  request.layout = m.layout;
  request.offset_px = view.offset_px;
  request.near_px = near;
  request.radius_px = radius_m * map_.px_per_m();
  // The turns tried, nearest first: 0, +step, -step, +2 step, ...
  request.turns_deg = {0.0};
  const double step = options_.heading_search_step_deg;
  for (double turn = step; options_.heading_search_deg > 0.0 && turn <= options_.heading_search_deg + 1e-9; turn += step) {
    request.turns_deg.push_back(turn);
    request.turns_deg.push_back(-turn);
  }
  // Before the first fix, the heights the ground under an unknown place may
  // put the vehicle at: nearest first, as the turns.
  // And for a lost track without a DEM, the heights its ground may have
  // drifted to since it was last fixed.
  double reach_percent = 0.0;
  if (track_.state == TrackState::initialising) {
    reach_percent = options_.first_fix_height_percent;
  } else if (track_.state == TrackState::lost && !terrain_) {
    reach_percent = options_.lost_track_height_percent;
  }
  for (const double scale : height_scales(options_.height_search_step_percent, reach_percent, kMinGlobalHeightScale)) {
    request.scales.push_back(scale);
  }
  return request;
}

double Localizer::ground_rise_found_m(const FrameView& view, const GlobalSearchResult& r) const {
  // With map.dem the ground under the fix is known from then on; without it
  // the frames after it are rectified at (or towards) the height it found.
  if (terrain_) return 0.0;
  const double rise = view.altitude_m * (1.0 - r.scale);
  // A first fix's height is the only one there is. A lost track's is one
  // search's on ground that has already misled it, in whole steps of
  // height_search_step_percent: the frames after it take the local height
  // search's share of the way, and that search finds the rest where it is
  // real (levir-low seed 3, the whole way: 7.4 -> 12.2 m; half: 6.4 m).
  return track_.state == TrackState::initialising ? rise : options_.height_search_gain * rise;
}

bool Localizer::global_fix(FrameView& view, const FrameMotion& m, cv::Point2d near, double radius_m, Estimate& e,
                           Fix* fix) {
  const GlobalSearchResult r = searches_.search_now(global_request(view, m, near, radius_m, false));
  e.times.global_ms = r.search_ms;
  e.level = SearchLevel::global;
  e.window_px = view.layout.config.hog.window;
  e.md = r.md;
  e.psr = r.psr;
  count_global(r);
  if (!r.fixed) return false;
  *fix = Fix{r.position_px, fix_covariance(view, r.match), r.turn_deg, ground_rise_found_m(view, r), view.altitude_m};
  return true;
}

Estimate Localizer::feed_image(std::int64_t t_ns, const cv::Mat& grey) { return register_motion(motion(t_ns, grey)); }

FrameMotion Localizer::reject_motion(FrameMotion m, Reason reason) const {
  m.reject = reason;
  return m;
}

double Localizer::height_above_terrain(double altitude_m) const {
  if (!terrain_) return altitude_m;
  std::optional<cv::Point2d> probe;
  {
    std::lock_guard<std::mutex> lock(probe_mutex_);
    probe = terrain_probe_en_;
  }
  // Before the first fix the vehicle may be anywhere on the map: the map's
  // mean ground is the best guess.
  if (!probe) return altitude_m - terrain_->mean();
  // The footprint's half-size follows the height, which follows the ground
  // under the footprint: two rounds settle it.
  double height = altitude_m - terrain_->height_at(*probe);
  for (int round = 0; round < 2; ++round) {
    const double half_m = std::max(height, kMinHeightM) * footprint_half_per_m(camera_);
    height = altitude_m - terrain_->mean_around(*probe, half_m);
  }
  return height;
}

void Localizer::rectify(FrameMotion& m) const {
  m.turn_deg = heading_turn_deg_;
  m.ground_rise_m = ground_rise_m_;
  const double altitude = std::max(m.height_above_terrain_m - m.ground_rise_m, kMinHeightM);
  // Rectified around where the window goes, large enough for the largest
  // layout; the largest window the frame covers is matched.
  const int side = hog_layouts_.front().window + 2 * options_.frame_margin_px;
  const cv::Point2d offset_m = window_offset_m(camera_, m.attitude, altitude, options_.geometry);
  m.window_offset_px = {offset_m.x * map_.px_per_m(), -offset_m.y * map_.px_per_m()};
  m.altitude_m = altitude;
  m.rectified = turned(rectify_frame(m.grey, camera_, m.attitude, altitude, map_.px_per_m(), side,
                                     camera_.distortion, offset_m),
                       m.turn_deg);
  m.layout = choose_layout(m.rectified, hog_layouts_, options_.min_coverage);
  // A frame too small for every window (very low altitude, steep tilt)
  // still carries the optical flow; it is only not registered.
  m.can_register = m.layout >= 0;
}

FrameMotion Localizer::brought_up_to_date(const FrameMotion& in) const {
  FrameMotion m = in;
  if (m.turn_deg != heading_turn_deg_ || m.ground_rise_m != ground_rise_m_) {
    const auto t = Clock::now();
    rectify(m);
    m.times.rectify_ms += ms_since(t);
  }
  if (m.flow_found) {
    // The step is proportional to the height it was found at.
    const double scale = std::max(m.previous_height_above_terrain_m - ground_rise_m_, kMinHeightM) /
                         std::max(m.previous_height_above_terrain_m, kMinHeightM);
    m.step_px *= scale;
    m.step_sigma_m *= scale;
  }
  return m;
}

FrameMotion Localizer::motion(std::int64_t t_ns, const cv::Mat& grey) {
  const auto start = Clock::now();
  const double cpu_start = thread_cpu_ms();
  FrameMotion m;
  m.t_ns = t_ns;
  if (grey.empty() || grey.type() != CV_8UC1 || grey.cols != camera_.width || grey.rows != camera_.height) {
    return reject_motion(m, Reason::frame_wrong_format);
  }
  if (t_ns <= last_frame_ns_) return reject_motion(m, Reason::frame_out_of_order);
  cv::Scalar mean, sd;
  cv::meanStdDev(grey, mean, sd);
  const double dark = cv::countNonZero(grey <= 5) / static_cast<double>(grey.total());
  const double bright = cv::countNonZero(grey >= 250) / static_cast<double>(grey.total());
  if (sd[0] < options_.min_contrast || dark > kSaturatedFraction || bright > kSaturatedFraction) {
    return reject_motion(m, Reason::frame_blank_or_saturated);
  }
  const auto gap = static_cast<std::int64_t>(options_.max_sensor_gap_s * 1e9);
  const auto attitude = attitude_.at(t_ns, gap);
  if (!attitude) return reject_motion(m, Reason::no_attitude_at_frame_time);
  const auto measured_altitude = altitude_.at(t_ns, gap);
  if (!measured_altitude) return reject_motion(m, Reason::no_altitude_at_frame_time);
  m.grey = grey;
  m.attitude = attitude->attitude;
  m.height_above_terrain_m = height_above_terrain(*measured_altitude);
  m.previous_height_above_terrain_m = previous_height_above_terrain_m_;

  const double since_last_s = static_cast<double>(t_ns - last_frame_ns_) * 1e-9;
  if (have_previous_ && since_last_s > options_.max_frame_gap_s) {
    // No flow across the gap; what it means for the track is the second
    // stage's to decide.
    tracker_.reset();
    have_previous_ = false;
    m.gap = true;
    m.gap_s = since_last_s;
  }

  auto t = Clock::now();
  rectify(m);
  m.times.rectify_ms = ms_since(t);

  // The optical-flow translation since the previous frame.
  t = Clock::now();
  const std::vector<PointPair> pairs = options_.motion == "none" ? std::vector<PointPair>{} : tracker_.track(grey);
  m.tracks = static_cast<int>(pairs.size());
  if (options_.motion != "none" && have_previous_) {
    TranslationInput in;
    in.pairs = &pairs;
    in.camera = camera_;
    in.attitude_previous = previous_attitude_.attitude;
    in.attitude_current = attitude->attitude;
    in.body_rates = (previous_attitude_.body_rates + attitude->body_rates) / 2.0;
    in.altitude_m = std::max(previous_height_above_terrain_m_, kMinHeightM);
    in.dt_s = static_cast<double>(t_ns - last_frame_ns_) * 1e-9;
    auto d = options_.motion == "homography" ? translation_by_homography(in) : translation_by_motion_field(in);
    if (d && std::hypot(d->x(), d->y()) > options_.max_speed_mps * in.dt_s) {
      m.notes.push_back(Reason::flow_implausible_speed);
      d.reset();
    }
    if (d) {
      m.step_px = {d->y() * map_.px_per_m(), -d->x() * map_.px_per_m()};  // (east, -north) in px
      m.step_sigma_m = options_.flow_sigma_fraction * std::hypot(d->x(), d->y());
      m.flow_found = true;
    } else {
      m.step_sigma_m = kNoFlowSigmaM;
    }
  }
  m.times.flow_ms = ms_since(t);
  last_frame_ns_ = t_ns;
  previous_attitude_ = *attitude;
  previous_height_above_terrain_m_ = m.height_above_terrain_m;
  have_previous_ = true;
  m.times.total_ms = ms_since(start);
  m.times.cpu_ms = thread_cpu_ms() - cpu_start;
  return m;
}

// The paper's loop for one frame: predict by the flow, search the map around
// the prediction, and re-initialise by global search when the track is lost.
Estimate Localizer::register_motion(const FrameMotion& from_motion_stage) {
  const auto start = Clock::now();
  const double cpu_start = thread_cpu_ms();
  Estimate e;
  e.t_ns = from_motion_stage.t_ns;
  e.times = from_motion_stage.times;
  if (from_motion_stage.reject != Reason::none) return reject(e, from_motion_stage.reject);
  if (map_levels_) map_levels_->start_frame();
  if (background()) collect_height(from_motion_stage);
  const FrameMotion m = brought_up_to_date(from_motion_stage);
  if (m.flow_found) odometry_px_ += m.step_px;
  e.times = m.times;
  for (Reason note : m.notes) count(note);
  if (!m.can_register) count(Reason::registration_frame_does_not_cover_the_window);
  if (m.gap) {
    cancel_global();  // the flow since its frame is broken
    heights_.cancel();
  }
  if (m.gap) flow_scale_.reset();
  if (m.gap && track_.state != TrackState::initialising) lose_track_over_gap(m.gap_s);
  e.tracks = m.tracks;
  e.accepted = true;
  if (pending_) collect_global(m, e);

  if (!m.can_register || (track_.state != TrackState::initialising && !options_.register_frames)) {
    carry_by_flow(m);
  } else {
    FrameView view{m.rectified, *layouts_.at(static_cast<size_t>(m.layout)), m.window_offset_px, m.altitude_m};
    // The layout chosen for the frame, whichever searches ran (a frame
    // waiting for a background search ran none).
    e.window_px = view.layout.config.hog.window;
    if (track_.state == TrackState::initialising) {
      first_fix(view, m, e);
    } else {
      register_on_track(view, m, e);
      look_again(view, m, e);
    }
  }
  // An unconfirmed jump is not published: the track it may replace is,
  // until the next frame's local search confirms it.
  describe(e, fallback_ && fallback_->jump ? fallback_->track : track_);
  if (terrain_ && e.has_position) {
    std::lock_guard<std::mutex> lock(probe_mutex_);
    terrain_probe_en_ = map_.pixel_to_local(e.map_px);
  }
  e.resets = resets_;
  e.global_search_running = pending_.has_value();
  e.times.total_ms = m.times.total_ms + ms_since(start);
  e.times.cpu_ms = m.times.cpu_ms + thread_cpu_ms() - cpu_start;
  return e;
}

void Localizer::start_search_thread() {
  if (!background()) return;
  searches_.start_thread();
  heights_.start_thread();
  if (map_levels_) map_levels_->start_maker(options_.search_worker.maker_nice);
}

void Localizer::stop_search_thread() {
  searches_.stop_thread();
  heights_.stop_thread();
  if (map_levels_) map_levels_->stop_maker();
}

void Localizer::warm_up() {
  const int side = hog_layouts_.front().window + 2 * options_.frame_margin_px;
  if (map_.width() < side || map_.height() < side) return;
  const cv::Rect middle((map_.width() - side) / 2, (map_.height() - side) / 2, side, side);
  RectifiedFrame frame;
  frame.image = map_.grey()(middle).clone();
  frame.covered = cv::Mat(side, side, CV_8U, cv::Scalar(255));
  const cv::Point2d centre(middle.x + side / 2.0, middle.y + side / 2.0);
  for (const auto& layout : layouts_) layout->matcher->match_near(frame, centre);
}

void Localizer::request_global(const FrameView& view, const FrameMotion& m, cv::Point2d near, double radius_m) {
  searches_.submit(global_request(view, m, near, radius_m, true));
  pending_ = PendingSearch{};  // flown from the origin, nothing collected
}

void Localizer::cancel_global() {
  searches_.cancel();
  pending_.reset();
}

void Localizer::collect_global(const FrameMotion& m, Estimate& e) {
  // Every frame after the searched one moves its answer on by its flow step.
  carry(pending_->flown, m);
  if (pending_->result) return;  // collected, waiting for a frame that can confirm it
  auto collected = searches_.collect(m.t_ns);
  if (!collected) return;
  e.times.global_ms = collected->waited_ms;
  if (collected->late) count(Reason::global_search_late);
  count_global(collected->result);
  pending_->result = std::move(collected->result);
}

std::optional<Localizer::Fix> Localizer::confirm_global(FrameView& view, const GlobalSearchResult& r,
                                                        const Track& flown, Estimate& e) {
  // Where the search's answer is now, as uncertain as the fix and the flow since.
  Track candidate = flown;
  candidate.position_px += r.position_px;
  candidate.fixed_px += r.position_px;
  candidate.covariance_m2 += fix_covariance(view, r.match);
  Fix fix;
  // The confirming match is this frame's search (timed with its own).
  const auto t = Clock::now();
  // Confirmed on this frame turned or scaled as the search's frame was (the
  // scales are tried unturned).
  const RectifiedFrame frame = r.scale != 1.0 ? scaled(view.frame, r.scale) : turned(view.frame, r.turn_deg);
  FrameView confirming{frame, view.layout, view.offset_px * r.scale, view.altitude_m * r.scale};
  const bool confirmed = match_near(confirming, candidate, e, &fix);
  e.times.search_ms += ms_since(t);
  if (!confirmed) return std::nullopt;
  fix.turn_deg = r.turn_deg;
  fix.ground_rise_m = ground_rise_found_m(view, r);
  fix.rectified_height_m = view.altitude_m;
  // The frame reports the search that found the place (the local match
  // only confirmed it), as a frame of the inline schedule does.
  e.level = SearchLevel::global;
  e.md = r.md;
  e.psr = r.psr;
  return fix;
}

void Localizer::take_first_fix(const Fix& fix, double psr, std::int64_t t_ns) {
  mark_fixed(fix);
  held_first_fix_px_.reset();
  // Flow alone (register_frames off) registers nothing after it that could
  // confirm it: its first fix is its starting point, published as it comes.
  if (options_.register_frames && options_.first_fix_min_psr > 0.0 && !stands_out(psr)) {
    count(Reason::first_fix_not_distinct);
    held_first_fix_px_ = fix.position_px;
    next_second_look_ns_ = t_ns + to_ns(options_.first_fix_look_again_s);
  }
}

bool Localizer::stands_out(double psr) const {
  return !std::isfinite(psr) || psr >= options_.first_fix_min_psr;
}

void Localizer::cancel_reinit() {
  if (!(pending_ && pending_->second_look)) cancel_global();
}

bool Localizer::second_look_replaces(cv::Point2d answer_px, const cv::Matx22d& covariance_m2, double psr) {
  // Two whole-map searches on frames seconds apart, each the best of the
  // map, agreeing on the place: what one weak peak could not show. The same
  // place, too, not only one a diffuse track allows (after a frame gap its
  // sigma grows by the speed it could fly): within the local search's reach.
  const bool same_place = cv::norm(answer_px - track_.position_px) <= config_.search.coarse_side / 2.0;
  if (same_place && within_sigmas(track_, answer_px, covariance_m2, kRadiusSigmas)) {
    count(Reason::first_fix_confirmed_by_second_look);
    held_first_fix_px_.reset();
    return false;
  }
  if (std::isfinite(psr) && stands_out(psr)) return true;
  count(Reason::first_fix_second_look_elsewhere);
  return false;
}

void Localizer::look_again(FrameView& view, const FrameMotion& m, Estimate& e) {
  const bool looking = pending_ && pending_->second_look;
  if (!held_first_fix_px_ || options_.first_fix_look_again_s <= 0.0) {
    if (looking) cancel_global();  // the track was confirmed meanwhile
    return;
  }
  if (background()) {
    if (looking && pending_->result) {
      const PendingSearch look = std::move(*pending_);
      pending_.reset();
      const GlobalSearchResult& r = *look.result;
      if (!r.fixed) return;
      const cv::Matx22d covariance = look.flown.total_covariance_m2() + fix_covariance(view, r.match);
      if (second_look_replaces(r.position_px + look.flown.position_px, covariance, r.psr)) {
        // Confirmed by this frame's local match there, as a first fix is.
        if (const std::optional<Fix> fix = confirm_global(view, r, look.flown, e)) take_first_fix(*fix, r.psr, e.t_ns);
      }
      return;
    }
    // From then on one look after the other, as the first fix was searched for.
    if (!pending_ && m.t_ns >= next_second_look_ns_) {
      request_global(view, m, track_.position_px, 0.0);
      pending_->second_look = true;
    }
    return;
  }
  if (m.t_ns < next_second_look_ns_) return;
  // The frame reports its own local search; the look adds its time.
  Estimate look = e;
  Fix fix;
  const bool found = global_fix(view, m, track_.position_px, 0.0, look, &fix);
  e.times.global_ms += look.times.global_ms;
  if (found && second_look_replaces(fix.position_px, fix.covariance_m2, look.psr)) take_first_fix(fix, look.psr, e.t_ns);
}

void Localizer::confirm_held_first_fix(cv::Point2d fix_px, int window_px, double psr) {
  if (!held_first_fix_px_) return;
  const bool distinct_global = psr >= 0.0 && stands_out(psr);
  const bool other_ground = cv::norm(fix_px - *held_first_fix_px_) >= window_px / 2.0;
  if (distinct_global || other_ground) held_first_fix_px_.reset();
}

bool Localizer::apply_first_fix(FrameView& view, Estimate& e) {
  const PendingSearch search = std::move(*pending_);
  pending_.reset();
  if (!search.result->fixed) return false;
  const std::optional<Fix> fix = confirm_global(view, *search.result, search.flown, e);
  if (!fix) {
    count(Reason::first_fix_not_confirmed);
    return false;
  }
  take_first_fix(*fix, search.result->psr, e.t_ns);
  return true;
}

bool Localizer::apply_reinit(FrameView& view, const NearTrack& near, Estimate& e) {
  const PendingSearch search = std::move(*pending_);
  pending_.reset();
  const GlobalSearchResult& r = *search.result;
  if (!r.fixed) {
    track_.state = TrackState::lost;
    return false;
  }
  // The policy of the inline schedule, on the answer moved to this frame;
  // its confirmation is this frame's local match there.
  if (refuses(judge_reinit(reinit_candidate(r.position_px + search.flown.position_px, r.md, r.psr, near), options_))) {
    return false;
  }
  const std::optional<Fix> fix = confirm_global(view, r, search.flown, e);
  if (!fix) {
    count(Reason::reinit_not_confirmed);
    return false;
  }
  ++resets_;
  mark_fixed(*fix);
  confirm_held_first_fix(fix->position_px, view.layout.config.hog.window, r.psr);
  return true;
}

ReinitCandidate Localizer::reinit_candidate(cv::Point2d fix_px, double md, double psr, const NearTrack& near) const {
  // Held against the track as this frame's local search left it.
  ReinitCandidate c;
  c.distance_px = cv::norm(fix_px - near.track_px);
  c.reach_px = std::max(config_.search.coarse_side / 2.0, kRadiusSigmas * track_.sigma_m() * map_.px_per_m());
  c.md = md;
  c.psr = psr;
  c.track_md_known = near.md_comparable;
  c.track_md = near.md;
  c.can_fall_back = held_by_flow_;
  c.track_lost = near.lost;
  return c;
}

bool Localizer::refuses(ReinitVerdict verdict) {
  if (verdict == ReinitVerdict::refused) count(Reason::reinit_not_better_than_track);
  if (verdict == ReinitVerdict::indistinct) count(Reason::reinit_jump_not_distinct);
  return verdict == ReinitVerdict::refused || verdict == ReinitVerdict::indistinct;
}

double Localizer::reinit_radius_m(const Track& track) const {
  // Within the radius or three sigmas of the track, whichever is wider.
  return options_.reinit_radius_m > 0.0 ? std::max(options_.reinit_radius_m, kRadiusSigmas * track.sigma_m()) : 0.0;
}

void Localizer::lose_track_over_gap(double gap_s) {
  // The vehicle may be anywhere it could fly in the gap.
  fallback_.reset();
  held_by_flow_ = false;
  grow(track_, options_.max_speed_mps * gap_s, 0.0);
  track_.state = TrackState::lost;
  count(Reason::frame_gap_track_lost);
}

void Localizer::carry_by_flow(const FrameMotion& m) {
  if (track_.state == TrackState::initialising) return;
  carry(track_, m);
  if (track_.state == TrackState::registered) track_.state = TrackState::predicted;
  if (fallback_) carry(fallback_->track, m);
}

void Localizer::first_fix(FrameView& view, const FrameMotion& m, Estimate& e) {
  // The first fix comes from global search for every method, so that all
  // start from the same place (optical flow alone needs one too).
  if (background()) {
    if (pending_ && pending_->result && apply_first_fix(view, e)) return;
    if (!pending_) request_global(view, m, track_.position_px, 0.0);
    return;
  }
  Fix fix;
  if (global_fix(view, m, track_.position_px, 0.0, e, &fix)) {
    remember_md(view.layout, e.md);
    take_first_fix(fix, e.psr, e.t_ns);
  }
}

void Localizer::register_on_track(FrameView& view, const FrameMotion& m, Estimate& e) {
  // The previous frame was a fix that stood: this frame's fix measures the
  // fixes' scatter against it.
  const bool after_fix = track_.state == TrackState::registered && !fallback_;
  carry(track_, m);
  const auto t = Clock::now();
  const NearTrack near = search_near_track(view, m, e);
  e.times.search_ms = ms_since(t);
  if (near.fixed) {
    // near.track_px is the flow's prediction (no re-initialisation pending).
    if (after_fix) scatter_.add((near.fix.position_px - near.track_px) * (1.0 / map_.px_per_m()));
    if (near.lost && options_.confirm_lost_fixes) {
      // A lost track's prediction has drifted beyond what one search square
      // holds, so its search was as much a draw at a wrong place as a find:
      // levir-low's one wrong fix after 70 failed frames (47 m off, taken
      // with a 1.7 m sigma) held the track there for the rest of the flight.
      // Like a re-initialisation's jump, the fix is published once the next
      // frame's local search confirms it, and the search for a
      // re-initialisation goes on meanwhile.
      Track kept = track_;
      mark_fixed(near.fix);
      fallback_ = Fallback{kept, true, true};
      return;
    }
    measure_flow_scale(near.fix.position_px);
    mark_fixed(near.fix, true);
    confirm_held_first_fix(near.fix.position_px, view.layout.config.hog.window, -1.0);
    cancel_reinit();  // the track found itself
    return;
  }
  track_.position_px = near.track_px;
  if (height_search_due(view, near)) {
    if (background()) {
      // Four more matches: beside the tracking, applied by the next frame,
      // so that this one does not wait for them (a frame that ran them took
      // 23-26 ms against 6).
      if (!heights_.pending()) heights_.submit(height_request(view, m, e, true));
    } else {
      const HeightSearchResult r = heights_.search_now(height_request(view, m, e, false));
      if (const std::optional<Fix> fix = take_height(r)) {
        e.md = r.match.md;
        e.psr = r.match.psr;
        e.level = r.match.level;
        e.match_px = r.vehicle_px;
        e.match_refused = Reason::none;
        mark_fixed(*fix);
        cancel_reinit();
        return;
      }
    }
  }
  ++track_.failures;
  if (background()) {
    // A held first fix's second look is look_again's, not a re-initialisation.
    const bool reinit_pending = pending_ && !pending_->second_look;
    if (reinit_pending && pending_->result && apply_reinit(view, near, e)) return;
    if (!pending_ && needs_reinit(near)) request_global(view, m, track_.position_px, reinit_radius_m(track_));
  } else if (needs_reinit(near) && reinitialise(view, m, near, e)) {
    return;
  }
  if (track_.state != TrackState::lost) track_.state = TrackState::predicted;
}

Localizer::NearTrack Localizer::search_near_track(FrameView& view, const FrameMotion& m, Estimate& e) {
  // The local search's distance can be held against a re-initialisation's
  // when both are HOG MDs (HOP's matcher). Not CFOG's, though it verifies the
  // global peaks itself: across dates the right place scores no better than
  // a wrong track's (levir-2date seed 3: 67 right jumps at 0.81-0.94, all
  // refused by the margin against the wrong track's 0.87-0.98, or its 1 where
  // its square lay off the map and nothing was scored); its jumps are held
  // to reinit_jump_min_psr instead.
  const bool comparable_with_reinit = view.layout.matcher->on_global_md_scale();
  NearTrack near;
  near.track_px = track_.position_px;
  near.lost = track_.state == TrackState::lost;
  // A lost track the flow still carries is searched around all the same: the
  // flow keeps it near the truth far longer than the failed searches suggest.
  bool searched = !near.lost || held_by_flow_;
  near.searched = searched;
  if (searched) near.fixed = match_near(view, track_, e, &near.fix);
  // The best MD the local search found near the track (its fix's, or the
  // rejected one's).
  near.md = e.md;
  near.md_comparable = searched && comparable_with_reinit;
  // A jump published only now that it is confirmed; a re-initialisation
  // published at once and not confirmed is gone back from.
  // (A confirmed lost fix is no reset; register_on_track cancels the
  // re-initialisation's search as for any fix of the track.)
  if (fallback_ && near.fixed == fallback_->jump && !fallback_->lost_fix) ++resets_;
  if (fallback_ && !near.fixed) {
    // The re-initialisation (or lost fix) was not confirmed: back to the
    // track before it, which gets its own local search (the one above was
    // around the candidate), so that the track can be fixed again and the
    // next re-initialisation is held to the track's MD.
    count(fallback_->lost_fix ? Reason::registration_lost_fix_not_confirmed : Reason::reinit_not_confirmed);
    Track before = fallback_->track;
    carry(before, m);
    track_ = before;
    near.track_px = before.position_px;
    near.lost = before.state == TrackState::lost;
    near.md_comparable = false;
    searched = !near.lost || held_by_flow_;
    near.searched = searched;
    if (searched) {
      near.fixed = match_near(view, track_, e, &near.fix);
      near.md = e.md;
      near.md_comparable = comparable_with_reinit;
    }
  }
  fallback_.reset();
  return near;
}

bool Localizer::needs_reinit(const NearTrack& near) const {
  // A held first fix's track is searched for by its second looks, over the
  // whole map: around it, a global search would take the place it is not
  // sure of as given (levir-2date seed 3 with its DEM: its re-initialisations
  // kept the second looks from ever running).
  if (held_first_fix_px_ && options_.first_fix_look_again_s > 0.0) return false;
  return near.lost || track_.failures >= options_.reinit_after_failures || track_.sigma_m() > options_.reinit_sigma_m;
}

bool Localizer::height_search_due(const FrameView& view, const NearTrack& near) const {
  // With map.dem the ground is known to better than the search's steps (a
  // DEM's metres against 10 % of the height): levir-low with its DEM, 3.2 m
  // RMSE without the search and 14 m with it.
  // Nor for a lost track: the heights are tried in the track's own square,
  // which a lost track's may not hold, and each is one more draw at a wrong
  // place (levir-low seed 2: a lost track 29 m off with a 21 m sigma was
  // "fixed" 40 m off at 1.7 m; holding such fixes for the next frame's
  // confirmation instead measured worse, levir-low 4.9 -> 12.7 m, as the
  // next frame confirms the same wrong place). A lost track's heights are
  // its re-initialisation's, around the place it may be
  // (lost_track_height_percent).
  if (terrain_ || options_.height_search_percent <= 0.0 || near.fixed || !near.searched || near.lost ||
      view.layout.matcher->absorbs_scale()) {
    return false;
  }
  // The ground changes slowly along a flight: the first failure after a fix
  // and then every so many, not every failed frame (each height is a match).
  return track_.failures % options_.height_search_every_failures == 0;
}

HeightSearchRequest Localizer::height_request(const FrameView& view, const FrameMotion& m, const Estimate& e,
                                              bool copy) {
  HeightSearchRequest r;
  r.id = next_search_id_++;
  r.t_ns = m.t_ns;
  r.frame = request_frame(view.frame, copy);
  r.layout = m.layout;
  r.offset_px = view.offset_px;
  r.altitude_m = view.altitude_m;
  r.track_px = track_.position_px;
  r.track_covariance_m2 = track_.total_covariance_m2();
  r.prediction_sigmas = kRadiusSigmas;
  r.as_is_md = e.md;
  r.as_is_vehicle_px = e.match_px;
  r.sources.scatter_sigma_m = scatter_.sigma_m();
  r.sources.altitude_m = view.altitude_m;
  r.sources.georeference_sigma_m = config_.map.georeference_sigma_m;
  return r;
}

std::optional<Localizer::Fix> Localizer::take_height(const HeightSearchResult& r) {
  if (!r.fixed) return std::nullopt;
  // The whole height found is what the frames' scale had been off by; the
  // frames after it take only a share of the way (one search scatters).
  relief_drift_.add(r.altitude_m * (1.0 - r.scale), r.altitude_m);
  ground_rise_m_ = ground_rise_m_ + options_.height_search_gain * r.altitude_m * (1.0 - r.scale);
  count(Reason::registration_height_corrected);
  return Fix{r.vehicle_px, r.covariance_m2};
}

void Localizer::collect_height(const FrameMotion& m) {
  const auto collected = heights_.collect(m.t_ns);
  if (!collected || track_.state == TrackState::initialising) return;
  // A fix of the searched frame: this frame's flow step carries it on, and
  // its local search looks around it at the height found.
  if (const std::optional<Fix> fix = take_height(collected->result)) {
    mark_fixed(*fix);
    cancel_reinit();
  }
}

bool Localizer::reinitialise(FrameView& view, const FrameMotion& m, const NearTrack& near, Estimate& e) {
  const Track before = track_;
  Fix fix;
  if (!global_fix(view, m, before.position_px, reinit_radius_m(before), e, &fix)) {
    track_.state = TrackState::lost;
    return false;
  }
  const ReinitCandidate c = reinit_candidate(fix.position_px, e.md, e.psr, near);
  const ReinitVerdict verdict = judge_reinit(c, options_);
  // Refused, the track is not lost: it stands and the next frame tries again.
  if (refuses(verdict)) return false;
  remember_md(view.layout, e.md);
  if (verdict == ReinitVerdict::tentative) {
    // The track as it stood (register_on_track put it where its local search looked).
    Track kept = before;
    kept.state = near.lost ? TrackState::lost : TrackState::predicted;
    fallback_ = Fallback{kept, is_jump(c)};
  }
  // Published now unless it is a jump waiting for its confirmation.
  if (!(fallback_ && fallback_->jump)) ++resets_;
  mark_fixed(fix);
  confirm_held_first_fix(fix.position_px, view.layout.config.hog.window, e.psr);
  return true;
}

}  // namespace hopnav
