#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace hopnav {

// Pyramidal Lucas-Kanade (Bouguet's formulation, as cv::calcOpticalFlowPyrLK)
// written for the tracker's one case: a small window on 8-bit frames. OpenCV's
// spends ~7,000 instructions setting up a 13-px window and ~3,400 per
// iteration (callgrind on the turku-single frames), over half of a whole
// frame's work. Here each level is kept in float with a reflected border, so
// a window is a few unaligned four-lane loads per row, and the Scharr
// derivatives are taken only on the pixels under the window (zero outside the
// image, as OpenCV's derivative images), then sampled at the point like the
// values. Same tracks as OpenCV's to ~0.001 px (LucasKanade.* tests).

// One frame's pyramid: level 0 the frame itself, each next one cv::pyrDown of
// the one before, in float with a border wide enough for any window that
// cv::calcOpticalFlowPyrLK would still look at (partly outside the image).
class LkPyramid {
 public:
  // Builds `levels` levels above the finest (fewer when they would get smaller
  // than the window), reusing this pyramid's buffers.
  void build(const cv::Mat& grey, int levels, int window_px);
  int levels() const { return static_cast<int>(padded_.size()) - 1; }  // above the finest
  cv::Size size(int level) const { return sizes_[static_cast<size_t>(level)]; }
  int border() const { return border_; }
  // The level with its border: pixel (x, y) of the level is at (x + border, y + border).
  const cv::Mat& padded(int level) const { return padded_[static_cast<size_t>(level)]; }

 private:
  std::vector<cv::Mat> padded_;
  std::vector<cv::Size> sizes_;
  std::vector<cv::Mat> bytes_;  // the 8-bit levels pyrDown works on (level 0 is the frame given)
  cv::Mat bordered_;             // a level with its border, before conversion to float
  int border_ = 0;
};

struct LkOptions {
  int window_px = 13;
  int max_iterations = 30;
  // Stop when a step is shorter than this (level px), on every level as
  // OpenCV does. 0.1 px on the coarser levels (their estimate is only the
  // next level's start) saved 13 % of the tracker's instructions, but the
  // flow-alone drift on LEVIR's low flight grew from 2.68 to 2.84-3.19 m: not kept.
  double epsilon_px = 0.01;
};

// Tracks points of `from` into `to` on `levels` levels above the finest (at
// most both pyramids' own). `at` holds each point's starting guess in `to`
// on entry (level-0 pixels) and where it converged on return; `ok` says
// whether it did: a window too flat to track (its smaller structure-tensor
// eigenvalue per pixel below OpenCV's default 1e-4 in its units) or one that
// leaves the image fails, as in cv::calcOpticalFlowPyrLK.
void track_lucas_kanade(const LkPyramid& from, const LkPyramid& to, const std::vector<cv::Point2f>& points,
                        std::vector<cv::Point2f>& at, std::vector<uchar>& ok, int levels, const LkOptions& options);

}  // namespace hopnav
