#include "hopnav/motion/feature_tracker.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace hopnav {
namespace {
// Forward-backward disagreement (px) above which a track is dropped.
constexpr float kMaxForwardBackwardPx = 1.0f;
}  // namespace

FeatureTracker::FeatureTracker(TrackerOptions options) : options_(options) {}

void FeatureTracker::reset() {
  previous_.release();
  points_.clear();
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

std::vector<PointPair> FeatureTracker::track(const cv::Mat& grey) {
  std::vector<PointPair> pairs;
  if (!previous_.empty() && previous_.size() == grey.size() && !points_.empty()) {
    std::vector<cv::Point2f> forward, backward;
    std::vector<uchar> ok_f, ok_b;
    std::vector<float> err;
    const cv::Size win(options_.lk_window_px, options_.lk_window_px);
    cv::calcOpticalFlowPyrLK(previous_, grey, points_, forward, ok_f, err, win, options_.lk_levels);
    cv::calcOpticalFlowPyrLK(grey, previous_, forward, backward, ok_b, err, win, options_.lk_levels);
    std::vector<cv::Point2f> kept;
    for (size_t i = 0; i < points_.size(); ++i) {
      if (!ok_f[i] || !ok_b[i]) continue;
      if (cv::norm(backward[i] - points_[i]) > kMaxForwardBackwardPx) continue;
      const cv::Point2f& q = forward[i];
      if (q.x < 0 || q.y < 0 || q.x > grey.cols - 1 || q.y > grey.rows - 1) continue;
      pairs.push_back({points_[i], q});
      kept.push_back(q);
    }
    points_ = kept;
  }
  grey.copyTo(previous_);
  if (static_cast<int>(points_.size()) < options_.min_tracks) detect(grey);
  return pairs;
}

}  // namespace hopnav
