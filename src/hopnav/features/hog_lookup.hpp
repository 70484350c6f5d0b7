#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "hopnav/features/hog_options.hpp"

namespace hopnav {

// The area windows may cover (`area`, or the whole map when empty), after
// checking the options, the map's type and that the area lies inside the map
// and holds at least one window; throws naming what is wrong.
cv::Rect validated_hog_area(const cv::Mat& grey_map, const HogOptions& options, cv::Rect area);

// The paper's "HOG lookup table at every pixel" of the map.
//
// Design: a HOG window descriptor is the concatenation of its normalised
// block histograms, and a block's histogram depends only on the block's own
// position. So the table stores the normalised block histogram of the block
// whose top-left is at EVERY map pixel; the descriptor of the window at any
// integer offset is then gathered from (window/stride)^2 table rows with no
// gradient, vote or normalisation work. Building it is one gradient pass
// (cv::HOGDescriptor::computeGradient on the whole map, so borders follow
// OpenCV exactly) and, per orientation bin, a separable correlation with the
// block's Gaussian x bilinear cell weights, which is what cv::HOGDescriptor
// accumulates pixel by pixel. Cost: block_histogram_size floats per pixel
// (36 x 4 B = 144 B/px for the paper's layout).
class HogLookupTable {
 public:
  // `area`: the part of the map that windows may cover (default: all of it),
  // so a search near a known position need not tabulate the whole map. The
  // values are the same as for the whole map: gradients at the area's border
  // read the map pixels outside it.
  HogLookupTable(const cv::Mat& grey_map, const HogOptions& options, cv::Rect area = cv::Rect());

  const HogOptions& options() const { return options_; }
  int window() const { return options_.window; }
  // Window top-left positions that lie fully on the map: 0..max_x, 0..max_y.
  int min_x() const { return area_.x; }
  int min_y() const { return area_.y; }
  int max_x() const { return area_.x + area_.width - options_.window; }
  int max_y() const { return area_.y + area_.height - options_.window; }
  bool contains_window(int x, int y) const {
    return x >= min_x() && y >= min_y() && x <= max_x() && y <= max_y();
  }

  // Normalised histogram of the block with top-left (x, y).
  const float* block(int x, int y) const {
    return &blocks_[index(x, y) * block_size_];
  }
  // Sum and sum of squares of that block's entries (for the distance).
  float block_sum(int x, int y) const { return block_sums_[2 * index(x, y)]; }
  float block_sum_squares(int x, int y) const { return block_sums_[2 * index(x, y) + 1]; }
  // The window descriptor at (x, y), in cv::HOGDescriptor::compute's order.
  std::vector<float> descriptor(int x, int y) const;

  size_t memory_bytes() const { return (blocks_.size() + block_sums_.size()) * sizeof(float); }
  double build_seconds() const { return build_seconds_; }

 private:
  size_t index(int x, int y) const {
    return static_cast<size_t>(y - area_.y) * block_cols_ + static_cast<size_t>(x - area_.x);
  }

  HogOptions options_;
  cv::Rect area_;
  int block_cols_;
  int block_rows_;
  size_t block_size_;
  std::vector<float> blocks_;
  std::vector<float> block_sums_;  // per block: sum, sum of squares
  double build_seconds_ = 0.0;
};

}  // namespace hopnav
