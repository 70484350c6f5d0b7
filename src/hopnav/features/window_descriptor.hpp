#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "hopnav/features/hog_options.hpp"

namespace hopnav {

// The HOG descriptor of a frame's window, equal to cv::HOGDescriptor::compute's
// on that window (to float rounding) and in its order; pixels around the
// window, where the image has them, feed the border gradients just as the
// map's neighbours do in the lookup table.
//
// Why not cv::HOGDescriptor::compute: it rebuilds its per-pixel weight tables
// on every call and visits each pixel once per block covering it. The block
// weights are separable (the Gaussian and the bilinear cell shares are each a
// product of an x and a y factor), so here each pixel's two votes go once
// into per-row sums for the cell columns covering it, and each cell row sums
// those rows; the weights are worked out once, when the layout is given.
class WindowDescriptor {
 public:
  explicit WindowDescriptor(const HogOptions& options);  // validates the layout

  const HogOptions& options() const { return options_; }
  // The window with top-left `origin`, options().window wide, of an 8-bit
  // grey image; throws when it does not lie inside the image.
  std::vector<float> compute(const cv::Mat& grey, cv::Point origin) const;

 private:
  // A pixel offset's share in one cell column (or row) of one block column
  // (or row): slot = block index * cells + cell index along the axis.
  struct Share {
    int slot;
    float weight;
  };

  // A pixel's two orientation votes, as cv::HOGDescriptor::computeGradient
  // gives them: magnitude shares into bins `bin` and `bin` + 1 (wrapped).
  struct Votes {
    float share[2];
    uchar bin[2];
  };
  // Without gamma correction a gradient is a pair of integer differences in
  // -255..255, so its votes are looked up: computed once for every pair by
  // OpenCV's own arithmetic (cv::cartToPolar and computeGradient's binning),
  // hence the same values, without a magnitude and arctangent per pixel.
  static constexpr int kMaxDifference = 255;
  static constexpr int kDifferences = 2 * kMaxDifference + 1;
  std::vector<Votes> votes_by_difference_;  // [(dy + 255) * 511 + dx + 255]; empty with gamma
  void tabulate_votes();
  void accumulate_looked_up(const cv::Mat& window, float* rows) const;
  void accumulate_from_opencv(const cv::Mat& window, float* rows) const;
  void add_votes(const Votes& v, int x, float* row) const;
  // One window row's sums: every cell column of every block column, all bins.
  size_t row_floats() const {
    return static_cast<size_t>(options_.blocks_per_side() * options_.cells_per_block_side() * options_.bins);
  }

  HogOptions options_;
  cv::HOGDescriptor gradient_;  // only its computeGradient is used (gamma correction)
  std::vector<Share> shares_;   // for every offset along an axis, its shares...
  std::vector<int> first_share_;  // ...from first_share_[j] to first_share_[j + 1]
};

// One-off form of WindowDescriptor(options).compute(grey, origin); it builds
// the layout's tables (~3 MB, milliseconds) on every call, so per-frame code
// holds a WindowDescriptor instead.
std::vector<float> compute_window_descriptor(const cv::Mat& grey, cv::Point origin, const HogOptions& options);

}  // namespace hopnav
