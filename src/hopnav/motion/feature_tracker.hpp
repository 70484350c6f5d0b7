#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "hopnav/motion/lucas_kanade.hpp"

namespace hopnav {

// Tracking at half size with a 13-px LK window halved the flow stage (3.5 to
// 1.6 ms a frame, one thread) with equal or smaller errors on the four
// standard flights (README, Speed): LK's cost is per point and window pixel.
// An 11-px window was faster still but doubled the step-direction error on
// the real Caliterra frames (10.8 vs 6.2 degrees median).
struct TrackerOptions {
  int max_corners = 150;
  double detect_scale = 0.5;   // corners are found on a reduced image (cost)
  double track_scale = 0.5;    // and tracked on the frame resized by this (1: full size)
  int min_tracks = 60;         // re-detect when fewer survive
  double quality_level = 0.01;
  int min_distance_px = 12;
  int lk_window_px = 13;
  int lk_levels = 3;
  // Track back from the current frame and drop tracks that do not return
  // within kMaxForwardBackwardPx; off: RANSAC alone.
  bool forward_backward = true;
  // Pyramid levels above the finest for the backward check. It starts where
  // the common motion (a similarity fitted to the forward tracks, so turns and
  // climbs included) says each track came from: a right track is a residual
  // away and converges on the finest level alone; levels only help a search
  // over large motion, which the check is not. 0 cut a tracking step from
  // 1.13 to 0.90 ms (BM_TrackFrame/50) with flow-alone errors equal or lower
  // on the four standard flights (README, Speed).
  int lk_backward_levels = 0;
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
  // Frames whose tracks were found only from the whole-frame shift (the
  // motion from the last frame's lost them), since construction.
  int retries() const { return retries_; }

 private:
  // work: the frame at track_scale; points_ and previous_ are at that scale too.
  void detect(const cv::Mat& work);
  std::vector<PointPair> track_from(const LkPyramid& pyramid, cv::Size size, cv::Point2f guess);
  cv::Point2f global_shift(const cv::Mat& work) const;
  // Where the common motion of the tracks says each forward point came from.
  std::vector<cv::Point2f> backward_starts(const std::vector<cv::Point2f>& forward,
                                           const std::vector<uchar>& ok) const;

  TrackerOptions options_;
  cv::Mat previous_;
  // The previous frame's LK pyramid: each frame's is built once and serves
  // the forward pass, the backward pass and the next frame.
  LkPyramid previous_pyramid_;
  LkPyramid pyramid_;  // this frame's; swapped with the previous to keep both buffers
  std::vector<cv::Point2f> points_;
  cv::Point2f last_shift_{0.0f, 0.0f};  // the image motion the next frame starts from
  bool previous_jumped_ = false;         // the last frame's motion was a jump (see track)
  int retries_ = 0;
};

}  // namespace hopnav
