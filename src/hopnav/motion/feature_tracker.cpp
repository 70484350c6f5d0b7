#include "hopnav/motion/feature_tracker.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "hopnav/core/statistics.hpp"

namespace hopnav {
namespace {
// Forward-backward disagreement (px) above which a track is dropped.
constexpr float kMaxForwardBackwardPx = 1.0f;
// Resolution of the whole-frame shift estimate (a quarter keeps it ~1 ms).
constexpr double kGlobalShiftScale = 0.25;

cv::Point2f median_shift(const std::vector<PointPair>& pairs) {
  if (pairs.empty()) return {0.0f, 0.0f};
  std::vector<double> dx, dy;
  for (const auto& p : pairs) {
    dx.push_back(p.current.x - p.previous.x);
    dy.push_back(p.current.y - p.previous.y);
  }
  return {static_cast<float>(median(dx)), static_cast<float>(median(dy))};
}
}  // namespace

FeatureTracker::FeatureTracker(TrackerOptions options) : options_(options) {}

void FeatureTracker::reset() {
  previous_.release();
  points_.clear();
  last_shift_ = {0.0f, 0.0f};
}

void FeatureTracker::detect(const cv::Mat& grey) {
  cv::Mat small;
  cv::resize(grey, small, cv::Size(), options_.detect_scale, options_.detect_scale, cv::INTER_AREA);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(small, corners, options_.max_corners, options_.quality_level,
                          options_.min_distance_px * options_.detect_scale);
  points_.clear();
  for (const auto& p : corners) {
    points_.emplace_back((p.x + 0.5f) / static_cast<float>(options_.detect_scale) - 0.5f,
                         (p.y + 0.5f) / static_cast<float>(options_.detect_scale) - 0.5f);
  }
}

std::vector<PointPair> FeatureTracker::track_from(const cv::Mat& grey, cv::Point2f guess) {
  std::vector<cv::Point2f> forward, backward;
  std::vector<uchar> ok_f, ok_b;
  std::vector<float> err;
  const cv::Size win(options_.lk_window_px, options_.lk_window_px);
  for (const auto& p : points_) forward.push_back(p + guess);
  const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
  cv::calcOpticalFlowPyrLK(previous_, grey, points_, forward, ok_f, err, win, options_.lk_levels, stop,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  cv::calcOpticalFlowPyrLK(grey, previous_, forward, backward, ok_b, err, win, options_.lk_levels);
  std::vector<PointPair> pairs;
  for (size_t i = 0; i < points_.size(); ++i) {
    if (!ok_f[i] || !ok_b[i]) continue;
    if (cv::norm(backward[i] - points_[i]) > kMaxForwardBackwardPx) continue;
    const cv::Point2f& q = forward[i];
    if (q.x < 0 || q.y < 0 || q.x > grey.cols - 1 || q.y > grey.rows - 1) continue;
    pairs.push_back({points_[i], q});
  }
  return pairs;
}

cv::Point2f FeatureTracker::global_shift(const cv::Mat& grey) const {
  cv::Mat a, b;
  cv::resize(previous_, a, cv::Size(), kGlobalShiftScale, kGlobalShiftScale, cv::INTER_AREA);
  cv::resize(grey, b, cv::Size(), kGlobalShiftScale, kGlobalShiftScale, cv::INTER_AREA);
  a.convertTo(a, CV_32F);
  b.convertTo(b, CV_32F);
  cv::Mat window;
  cv::createHanningWindow(window, a.size(), CV_32F);
  const cv::Point2d shift = cv::phaseCorrelate(a, b, window);
  return {static_cast<float>(shift.x / kGlobalShiftScale), static_cast<float>(shift.y / kGlobalShiftScale)};
}

std::vector<PointPair> FeatureTracker::track(const cv::Mat& grey) {
  std::vector<PointPair> pairs;
  if (!previous_.empty() && previous_.size() == grey.size() && !points_.empty()) {
    // Constant image velocity as the starting guess; when too few tracks
    // survive from it (a long gap between frames, a gust), the whole-frame
    // shift by phase correlation gives LK a start it converges from.
    pairs = track_from(grey, last_shift_);
    if (static_cast<int>(pairs.size()) < options_.min_tracks / 2) {
      std::vector<PointPair> retried = track_from(grey, global_shift(grey));
      if (retried.size() > pairs.size()) pairs = std::move(retried);
    }
    points_.clear();
    for (const auto& p : pairs) points_.push_back(p.current);
    last_shift_ = median_shift(pairs);
  }
  grey.copyTo(previous_);
  if (static_cast<int>(points_.size()) < options_.min_tracks) detect(grey);
  return pairs;
}

}  // namespace hopnav
