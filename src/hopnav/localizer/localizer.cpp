#include "hopnav/localizer/localizer.hpp"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/cpu_time.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/frame/frame_rectifier.hpp"
#include "hopnav/localizer/reinit_policy.hpp"
#include "hopnav/motion/translation.hpp"
#include "hopnav/search/correlation_signal.hpp"
#include "hopnav/search/ncc_search.hpp"
#include "hopnav/core/statistics.hpp"

namespace hopnav {
namespace {
// Sensor readings kept for interpolation: a few seconds at IMU rates.
constexpr size_t kSensorCapacity = 1000;
// Without a usable flow estimate the prediction's 1-sigma grows by this.
constexpr double kNoFlowSigmaM = 5.0;
// Frames whose grey levels are nearly all at one end are saturated or black.
constexpr double kSaturatedFraction = 0.95;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The matched window (side w) in the middle of the rectified frame, whose
// margin holds the neighbours the window's edge gradients see.
cv::Rect middle_window(const cv::Mat& rectified, int w) {
  return {(rectified.cols - w) / 2, (rectified.rows - w) / 2, w, w};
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

Localizer::Localizer(const Map& map, const HopConfig& config, const LocalizerOptions& options,
                     const CameraOptions& camera)
    : map_(map),
      config_(config),
      options_(options),
      camera_(camera),
      registrar_(map, config),
      tracker_(options.tracker),
      attitude_(kSensorCapacity),
      altitude_(kSensorCapacity) {
  if (options_.matcher == "gradient_ncc") {
    map_signal_ = correlation_image(map_.grey(), options_.gradient_signal, options_.gradient_blur_px);
    map_signal_.setTo(0, map_.valid() == 0);
  }
  if (options_.matcher == "orb" || options_.matcher == "sift") {
    FeatureSearchOptions f = options_.features;
    f.detector = options_.matcher;
    feature_search_.emplace(f);
  }
}

bool Localizer::feed_attitude(std::int64_t t_ns, const Eigen::Quaterniond& q, const Eigen::Vector3d& rates) {
  const double norm = q.norm();
  if (!q.coeffs().allFinite() || !rates.allFinite() || std::abs(norm - 1.0) > 0.1) {
    count("attitude_invalid");
    return false;
  }
  if (!attitude_.push({t_ns, q.normalized(), rates})) {
    count("attitude_out_of_order");
    return false;
  }
  return true;
}

bool Localizer::feed_altitude(std::int64_t t_ns, double altitude_m) {
  if (!std::isfinite(altitude_m) || altitude_m <= 0.0) {
    count("altitude_invalid");
    return false;
  }
  if (!altitude_.push(t_ns, altitude_m)) {
    count("altitude_out_of_order");
    return false;
  }
  return true;
}

void Localizer::count(const std::string& reason) {
  const std::lock_guard<std::mutex> lock(rejected_mutex_);
  ++rejected_[reason];
}

std::map<std::string, int> Localizer::rejected() const {
  const std::lock_guard<std::mutex> lock(rejected_mutex_);
  return rejected_;
}

Estimate Localizer::reject(Estimate e, const std::string& reason) {
  count(reason);
  e.accepted = false;
  e.reject_reason = reason;
  describe_state(e);
  return e;
}

void Localizer::describe_state(Estimate& e) const { describe(e, state_, position_px_, sigma_m_); }

void Localizer::describe(Estimate& e, TrackState state, cv::Point2d position_px, double sigma_m) const {
  e.state = state;
  e.has_position = state != TrackState::initialising;
  if (e.has_position) {
    e.map_px = position_px;
    e.position = map_.pixel_to_latlon(position_px);
  }
  e.sigma_m = sigma_m;
}

double Localizer::grown_sigma(double sigma_m, double step_sigma_m) const {
  return std::sqrt(sigma_m * sigma_m + step_sigma_m * step_sigma_m +
                   options_.flow_sigma_floor_m * options_.flow_sigma_floor_m);
}

void Localizer::mark_fixed() {
  state_ = TrackState::registered;
  held_by_flow_ = true;
  sigma_m_ = options_.fix_sigma_px / map_.px_per_m();
  failures_ = 0;
}

bool Localizer::md_rose(double md) const {
  constexpr size_t kMinHistory = 5;
  if (options_.md_rise_limit <= 0.0 || recent_md_.size() < kMinHistory) return false;
  return md > median(std::vector<double>(recent_md_.begin(), recent_md_.end())) + options_.md_rise_limit;
}

void Localizer::remember_md(double md) {
  recent_md_.push_back(md);
  while (static_cast<int>(recent_md_.size()) > options_.md_history) recent_md_.pop_front();
}

bool Localizer::register_by_ncc(const cv::Mat& rectified, cv::Point2d predicted, Estimate& e) {
  const cv::Rect middle = middle_window(rectified, config_.hog.window);
  const bool gradient = options_.matcher == "gradient_ncc";
  // The signal of the whole rectified frame, then its middle: the blur and
  // gradients at the window's edge see real neighbours, as in the map.
  const cv::Mat window =
      gradient ? correlation_image(rectified, options_.gradient_signal, options_.gradient_blur_px)(middle)
               : rectified(middle);
  const NccResult r = ncc_search(gradient ? map_signal_ : map_.grey(), window, registrar_.top_left_of(predicted),
                                 config_.search.coarse_side, options_.ncc_min_score);
  e.level = SearchLevel::coarse;
  e.md = 1.0 - r.score;
  e.psr = 0.0;
  if (!r.accepted) return false;
  position_px_ = registrar_.centre_of(r.top_left);
  return true;
}

bool Localizer::register_by_features(const cv::Mat& rectified, cv::Point2d predicted, Estimate& e) {
  const cv::Rect middle = middle_window(rectified, config_.hog.window);
  const FeatureResult r = feature_search_->locate(map_.grey(), rectified(middle), predicted, config_.search.coarse_side);
  e.level = SearchLevel::coarse;
  // The score scale of the other matchers (0 best): the share of matches the
  // homography rejects; PSR slot: the inlier count.
  e.md = r.matches > 0 ? 1.0 - static_cast<double>(r.inliers) / r.matches : 1.0;
  e.psr = r.inliers;
  if (!r.accepted) return false;
  position_px_ = r.centre;
  return true;
}

bool Localizer::register_near(const cv::Mat& rectified, cv::Point2d predicted, Estimate& e) {
  if (options_.matcher == "ncc" || options_.matcher == "gradient_ncc") return register_by_ncc(rectified, predicted, e);
  if (feature_search_) return register_by_features(rectified, predicted, e);
  const Registration r = registrar_.locate_near(rectified, predicted);
  e.level = r.level;
  e.md = r.md;
  e.psr = r.psr;
  e.evaluated = r.evaluated;
  if (!r.fixed) return false;
  if (md_rose(r.md)) {
    count("registration_md_rise");
    return false;
  }
  if (options_.gate_sigmas > 0.0 && options_.motion != "none") {
    const double fix_sigma = options_.fix_sigma_px / map_.px_per_m();
    const double limit = options_.gate_sigmas * std::sqrt(sigma_m_ * sigma_m_ + fix_sigma * fix_sigma);
    if (cv::norm(r.centre - predicted) / map_.px_per_m() > limit) {
      count("registration_inconsistent_with_prediction");
      return false;
    }
  }
  remember_md(r.md);
  position_px_ = r.centre;
  return true;
}

bool Localizer::register_global(const cv::Mat& rectified, Estimate& e, double radius_m) {
  const auto start = Clock::now();
  const Registration r = registrar_.locate_global(rectified, position_px_, radius_m * map_.px_per_m());
  e.times.global_ms = ms_since(start);
  e.level = SearchLevel::global;
  e.md = r.md;
  e.psr = r.psr;
  if (!r.fixed) return false;
  if (r.psr < options_.global_min_psr) {
    count("global_fix_weak_psr");
    return false;
  }
  position_px_ = r.centre;
  return true;
}

Estimate Localizer::feed_image(std::int64_t t_ns, const cv::Mat& grey) { return register_motion(motion(t_ns, grey)); }

FrameMotion Localizer::reject_motion(FrameMotion m, const std::string& reason) const {
  m.reject_reason = reason;
  return m;
}

FrameMotion Localizer::motion(std::int64_t t_ns, const cv::Mat& grey) {
  const auto start = Clock::now();
  const double cpu_start = thread_cpu_ms();
  FrameMotion m;
  m.t_ns = t_ns;
  if (grey.empty() || grey.type() != CV_8UC1 || grey.cols != camera_.width || grey.rows != camera_.height) {
    return reject_motion(m, "frame_wrong_format");
  }
  if (t_ns <= last_frame_ns_) return reject_motion(m, "frame_out_of_order");
  cv::Scalar mean, sd;
  cv::meanStdDev(grey, mean, sd);
  const double dark = cv::countNonZero(grey <= 5) / static_cast<double>(grey.total());
  const double bright = cv::countNonZero(grey >= 250) / static_cast<double>(grey.total());
  if (sd[0] < options_.min_contrast || dark > kSaturatedFraction || bright > kSaturatedFraction) {
    return reject_motion(m, "frame_blank_or_saturated");
  }
  const auto gap = static_cast<std::int64_t>(options_.max_sensor_gap_s * 1e9);
  const auto attitude = attitude_.at(t_ns, gap);
  if (!attitude) return reject_motion(m, "no_attitude_at_frame_time");
  const auto altitude = altitude_.at(t_ns, gap);
  if (!altitude) return reject_motion(m, "no_altitude_at_frame_time");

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
  const int side = config_.hog.window + 2 * options_.frame_margin_px;
  m.rectified = rectify_frame(grey, camera_, attitude->attitude, *altitude, map_.px_per_m(), side, options_.distortion);
  m.times.rectify_ms = ms_since(t);
  // A frame too small for the window (low altitude, steep tilt) still
  // carries the optical flow; it is only not registered.
  m.can_register = m.rectified.coverage(config_.hog.window) >= options_.min_coverage;
  if (!m.can_register) m.notes.push_back("registration_frame_does_not_cover_the_window");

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
    in.altitude_m = previous_altitude_;
    in.dt_s = static_cast<double>(t_ns - last_frame_ns_) * 1e-9;
    auto d = options_.motion == "homography" ? translation_by_homography(in) : translation_by_motion_field(in);
    if (d && std::hypot(d->x(), d->y()) > options_.max_speed_mps * in.dt_s) {
      m.notes.push_back("flow_implausible_speed");
      d.reset();
    }
    if (d) {
      m.step_px = {d->y() * map_.px_per_m(), -d->x() * map_.px_per_m()};  // (east, -north) in px
      m.step_sigma_m = options_.flow_sigma_fraction * std::hypot(d->x(), d->y());
    } else {
      m.step_sigma_m = kNoFlowSigmaM;
    }
  }
  m.times.flow_ms = ms_since(t);
  last_frame_ns_ = t_ns;
  previous_attitude_ = *attitude;
  previous_altitude_ = *altitude;
  have_previous_ = true;
  m.times.total_ms = ms_since(start);
  m.times.cpu_ms = thread_cpu_ms() - cpu_start;
  return m;
}

Estimate Localizer::register_motion(const FrameMotion& m) {
  const auto start = Clock::now();
  const double cpu_start = thread_cpu_ms();
  Estimate e;
  e.t_ns = m.t_ns;
  e.times = m.times;
  if (!m.reject_reason.empty()) return reject(e, m.reject_reason);
  for (const auto& note : m.notes) count(note);
  if (m.gap && state_ != TrackState::initialising) {
    // The vehicle may be anywhere it could fly in the gap.
    tentative_ = false;
    held_by_flow_ = false;
    sigma_m_ = grown_sigma(sigma_m_, options_.max_speed_mps * m.gap_s);
    state_ = TrackState::lost;
    count("frame_gap_track_lost");
  }
  e.tracks = m.tracks;
  e.accepted = true;
  const bool can_register = m.can_register;
  const cv::Mat& rectified = m.rectified.image;
  const cv::Point2d step_px = m.step_px;
  const double step_sigma = m.step_sigma_m;

  if (!can_register) {
    if (state_ != TrackState::initialising) {
      position_px_ += step_px;
      sigma_m_ = grown_sigma(sigma_m_, step_sigma);
      if (state_ == TrackState::registered) state_ = TrackState::predicted;
      if (tentative_) {
        fallback_px_ += step_px;
        fallback_sigma_m_ = grown_sigma(fallback_sigma_m_, step_sigma);
      }
    }
  } else if (state_ == TrackState::initialising) {
    // The first fix comes from global search for every method, so that all
    // start from the same place (optical flow alone needs one too).
    if (register_global(rectified, e)) {
      remember_md(e.md);
      mark_fixed();
    }
  } else {
    const cv::Point2d predicted = position_px_ + step_px;
    position_px_ = predicted;
    sigma_m_ = grown_sigma(sigma_m_, step_sigma);
    bool fixed = false;
    if (options_.register_frames) {
      const auto t = Clock::now();
      bool lost = state_ == TrackState::lost;
      const bool hop_scale = options_.matcher == "hop" && !feature_search_;
      if (!lost) fixed = register_near(rectified, predicted, e);
      // The best MD the local search found near the track (its fix's, or
      // the rejected one's); only the HOG matcher's is on the global scale.
      double track_md = e.md;
      bool track_md_comparable = !lost && hop_scale;
      cv::Point2d track = predicted;
      if (tentative_ && !fixed) {
        // The re-initialisation was not confirmed: back to the track before
        // it, which gets its own local search (the one above was around the
        // re-initialisation), so that the track can be fixed again and the
        // next re-initialisation is held to the track's MD.
        count("reinit_not_confirmed");
        track = fallback_px_ + step_px;
        sigma_m_ = grown_sigma(fallback_sigma_m_, step_sigma);
        failures_ = fallback_failures_;
        state_ = fallback_state_;
        lost = state_ == TrackState::lost;
        track_md_comparable = false;
        if (!lost) {
          fixed = register_near(rectified, track, e);
          track_md = e.md;
          track_md_comparable = hop_scale;
        }
      }
      e.times.search_ms = ms_since(t);
      tentative_ = false;
      if (!fixed) {
        position_px_ = track;
        ++failures_;
        if (lost || failures_ >= options_.reinit_after_failures || sigma_m_ > options_.reinit_sigma_m) {
          const double sigma_before = sigma_m_;
          const int failures_before = failures_;
          // Within the radius or three sigmas of the track, whichever is wider.
          constexpr double kRadiusSigmas = 3.0;
          const double radius =
              options_.reinit_radius_m > 0.0 ? std::max(options_.reinit_radius_m, kRadiusSigmas * sigma_m_) : 0.0;
          fixed = register_global(rectified, e, radius);
          if (!fixed) {
            position_px_ = track;
            state_ = TrackState::lost;
          } else {
            ReinitCandidate c;
            c.distance_px = cv::norm(position_px_ - track);
            c.reach_px = std::max(config_.search.coarse_side / 2.0, kRadiusSigmas * sigma_before * map_.px_per_m());
            c.md = e.md;
            c.track_md_known = track_md_comparable;
            c.track_md = track_md;
            c.can_fall_back = held_by_flow_;
            c.track_lost = lost;
            const ReinitVerdict verdict = judge_reinit(c, options_);
            if (verdict == ReinitVerdict::refused) {
              // Not lost: the track stands and the next frame tries again.
              count("reinit_not_better_than_track");
              fixed = false;
              position_px_ = track;
            } else {
              remember_md(e.md);
            }
            if (verdict == ReinitVerdict::tentative) {
              tentative_ = true;
              tentative_jump_ = is_jump(c);
              fallback_state_ = lost ? TrackState::lost : TrackState::predicted;
              fallback_px_ = track;
              fallback_sigma_m_ = sigma_before;
              fallback_failures_ = failures_before;
            }
          }
        }
      }
    }
    if (fixed) {
      mark_fixed();
    } else if (state_ != TrackState::lost) {
      state_ = TrackState::predicted;
    }
  }
  if (tentative_ && tentative_jump_) {
    // An unconfirmed jump is not published: the track it may replace is,
    // until the next frame's local search confirms it.
    describe(e, fallback_state_, fallback_px_, fallback_sigma_m_);
  } else {
    describe_state(e);
  }
  e.times.total_ms = m.times.total_ms + ms_since(start);
  e.times.cpu_ms = m.times.cpu_ms + thread_cpu_ms() - cpu_start;
  return e;
}

}  // namespace hopnav
