#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace hopnav {

struct TrackerOptions {
  int max_corners = 150;
  double detect_scale = 0.5;   // corners are found on a reduced image (cost), tracked at full size
  int min_tracks = 60;         // re-detect when fewer survive
  double quality_level = 0.01;
  int min_distance_px = 12;
  int lk_window_px = 21;
  int lk_levels = 3;
};

struct PointPair {
  cv::Point2f previous, current;  // raw frame pixels
};

// Shi-Tomasi "good features to track" + pyramidal Lucas-Kanade between
// consecutive frames, keeping tracks alive and detecting again only when
// they thin out (detection dominates the cost, prior-measurements.md).
// Tracks failing the forward-backward check are dropped.
class FeatureTracker {
 public:
  explicit FeatureTracker(TrackerOptions options = {});

  // Pairs between the previous frame given and this one (empty on the first).
  std::vector<PointPair> track(const cv::Mat& grey);
  void reset();

 private:
  void detect(const cv::Mat& grey);
  std::vector<PointPair> track_from(const cv::Mat& grey, cv::Point2f guess);
  cv::Point2f global_shift(const cv::Mat& grey) const;

  TrackerOptions options_;
  cv::Mat previous_;
  std::vector<cv::Point2f> points_;
  cv::Point2f last_shift_{0.0f, 0.0f};  // median image motion of the last pair
};

}  // namespace hopnav
