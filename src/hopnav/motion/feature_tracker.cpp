#include "hopnav/motion/feature_tracker.hpp"

#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/statistics.hpp"

namespace hopnav {
namespace {
// Forward-backward disagreement (raw frame px) above which a track is dropped.
constexpr float kMaxForwardBackwardPx = 1.0f;
// Resolution of the whole-frame shift estimate (a quarter keeps it ~1 ms).
constexpr double kGlobalShiftScale = 0.25;
// The backward check's starting motion: a similarity fitted by RANSAC to at
// least this many forward tracks, inliers within this (tracking image px).
constexpr size_t kMinSimilarityTracks = 8;
constexpr double kSimilarityInlierPx = 2.0;

cv::Point2f median_shift(const std::vector<PointPair>& pairs) {
  if (pairs.empty()) return {0.0f, 0.0f};
  std::vector<double> dx, dy;
  for (const auto& p : pairs) {
    dx.push_back(p.current.x - p.previous.x);
    dy.push_back(p.current.y - p.previous.y);
  }
  return {static_cast<float>(median(dx)), static_cast<float>(median(dy))};
}

// A pixel of an image resized by `scale` in the image it was resized from
// (pixel centres line up).
cv::Point2f unscaled(cv::Point2f p, double scale) {
  const auto s = static_cast<float>(scale);
  return {(p.x + 0.5f) / s - 0.5f, (p.y + 0.5f) / s - 0.5f};
}

cv::Mat resized(const cv::Mat& image, double scale) {
  if (scale == 1.0) return image;
  cv::Mat small;
  cv::resize(image, small, cv::Size(), scale, scale, cv::INTER_AREA);
  return small;
}
}  // namespace

FeatureTracker::FeatureTracker(TrackerOptions options) : options_(options) {}

void FeatureTracker::reset() {
  previous_.release();  // the pyramids' buffers are kept: allocating them anew costs more than building
  points_.clear();
  last_shift_ = {0.0f, 0.0f};
  previous_jumped_ = false;
}

void FeatureTracker::detect(const cv::Mat& work) {
  // Corners are found at detect_scale of the raw frame, tracked at track_scale.
  const double scale = std::min(1.0, options_.detect_scale / options_.track_scale);
  const cv::Mat small = resized(work, scale);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(small, corners, options_.max_corners, options_.quality_level,
                          options_.min_distance_px * options_.detect_scale);
  points_.clear();
  for (const auto& p : corners) points_.push_back(unscaled(p, scale));
}

std::vector<PointPair> FeatureTracker::track_from(const LkPyramid& pyramid, cv::Size size,
                                                  cv::Point2f guess) {
  std::vector<cv::Point2f> forward, backward;
  std::vector<uchar> ok_f, ok_b;
  LkOptions lk;
  lk.window_px = options_.lk_window_px;
  for (const auto& p : points_) forward.push_back(p + guess);
  track_lucas_kanade(previous_pyramid_, pyramid, points_, forward, ok_f, options_.lk_levels, lk);
  if (options_.forward_backward) {
    // Backward from the common motion, not from where each track began: a
    // wrong track started at its own origin would find its way back there and
    // pass the check; started from the common motion it lands where its wrong
    // match really comes from. The start is close for a right track, so LK
    // needs fewer pyramid levels (lk_backward_levels).
    backward = backward_starts(forward, ok_f);
    track_lucas_kanade(pyramid, previous_pyramid_, forward, backward, ok_b,
                       std::min(options_.lk_backward_levels, options_.lk_levels), lk);
  }
  const auto max_disagreement = static_cast<float>(kMaxForwardBackwardPx * options_.track_scale);
  std::vector<PointPair> pairs;
  for (size_t i = 0; i < points_.size(); ++i) {
    if (!ok_f[i]) continue;
    if (options_.forward_backward && (!ok_b[i] || cv::norm(backward[i] - points_[i]) > max_disagreement)) continue;
    const cv::Point2f& q = forward[i];
    if (q.x < 0 || q.y < 0 || q.x > size.width - 1 || q.y > size.height - 1) continue;
    pairs.push_back({points_[i], q});
  }
  return pairs;
}

std::vector<cv::Point2f> FeatureTracker::backward_starts(const std::vector<cv::Point2f>& forward,
                                                         const std::vector<uchar>& ok) const {
  std::vector<cv::Point2f> from, to;
  for (size_t i = 0; i < points_.size(); ++i) {
    if (ok[i]) from.push_back(forward[i]), to.push_back(points_[i]);
  }
  std::vector<cv::Point2f> starts;
  // The common motion back: rotation, scale and shift (a yawing or climbing
  // vehicle moves the frame's corners away from its median motion).
  cv::Mat back;
  if (from.size() >= kMinSimilarityTracks) {
    back = cv::estimateAffinePartial2D(from, to, cv::noArray(), cv::RANSAC, kSimilarityInlierPx);
  }
  if (!back.empty()) {
    cv::transform(forward, starts, back);
    return starts;
  }
  std::vector<PointPair> pairs;  // too few tracks for a fit: the median shift
  for (size_t i = 0; i < to.size(); ++i) pairs.push_back({to[i], from[i]});
  const cv::Point2f motion = median_shift(pairs);
  for (const auto& q : forward) starts.push_back(q - motion);
  return starts;
}

cv::Point2f FeatureTracker::global_shift(const cv::Mat& work) const {
  const double scale = std::min(1.0, kGlobalShiftScale / options_.track_scale);
  cv::Mat a, b;
  resized(previous_, scale).convertTo(a, CV_32F);
  resized(work, scale).convertTo(b, CV_32F);
  cv::Mat window;
  cv::createHanningWindow(window, a.size(), CV_32F);
  const cv::Point2d shift = cv::phaseCorrelate(a, b, window);
  return {static_cast<float>(shift.x / scale), static_cast<float>(shift.y / scale)};
}

std::vector<PointPair> FeatureTracker::track(const cv::Mat& grey) {
  const cv::Mat work = resized(grey, options_.track_scale);
  std::vector<PointPair> pairs;
  pyramid_.build(work, options_.lk_levels, options_.lk_window_px);
  if (!previous_.empty() && previous_.size() == work.size() && !points_.empty()) {
    // Constant image velocity as the starting guess; when too few tracks
    // survive from it (a long gap between frames, a gust), the whole-frame
    // shift by phase correlation gives LK a start it converges from.
    const int enough = options_.min_tracks / 2;
    pairs = track_from(pyramid_, work.size(), last_shift_);
    bool jumped = false;  // the motion was found only from the whole-frame shift
    if (static_cast<int>(pairs.size()) < enough) {
      std::vector<PointPair> retried = track_from(pyramid_, work.size(), global_shift(work));
      jumped = retried.size() > pairs.size();
      if (jumped) pairs = std::move(retried);
    }
    points_.clear();
    for (const auto& p : pairs) points_.push_back(p.current);
    // The next frame starts from this one's motion, but not from a single
    // jump's (frames missed in between, a kidnapping: the motion goes on
    // after it as before it). A jump's motion as the next start had cost
    // that frame a retry of its own (the latency benchmark's kidnapping:
    // flow 5.8 ms on the frame after the jump instead of 1.5). Two jumps in
    // a row are a new motion (a gust), which the frames after them start from.
    retries_ += jumped;
    if (!jumped || previous_jumped_) last_shift_ = median_shift(pairs);
    previous_jumped_ = jumped;
  }
  work.copyTo(previous_);
  std::swap(previous_pyramid_, pyramid_);
  if (static_cast<int>(points_.size()) < options_.min_tracks) detect(work);
  // Pairs in raw frame pixels, whatever the tracking resolution.
  if (options_.track_scale != 1.0) {
    for (auto& p : pairs) p = {unscaled(p.previous, options_.track_scale), unscaled(p.current, options_.track_scale)};
  }
  return pairs;
}

}  // namespace hopnav
