#include "hopnav/features/window_descriptor.hpp"

#include "hopnav/core/error.hpp"
#include "hopnav/features/hog_weights.hpp"

namespace hopnav {
namespace {
HogOptions validated(const HogOptions& options) {
  options.validate();
  return options;
}
}  // namespace

WindowDescriptor::WindowDescriptor(const HogOptions& options)
    : options_(validated(options)), gradient_(options.make_descriptor()) {
  const std::vector<std::vector<float>> weights = hog_axis_weights(options_);
  const int cells = options_.cells_per_block_side();
  std::vector<std::vector<Share>> per_offset(static_cast<size_t>(options_.window));
  for (int b = 0; b < options_.blocks_per_side(); ++b) {
    for (int j = 0; j < options_.block; ++j) {
      for (int c = 0; c < cells; ++c) {
        const float w = weights[static_cast<size_t>(c)][static_cast<size_t>(j)];
        if (w != 0.0f) per_offset[static_cast<size_t>(b * options_.stride + j)].push_back({b * cells + c, w});
      }
    }
  }
  for (const auto& offset : per_offset) {
    first_share_.push_back(static_cast<int>(shares_.size()));
    shares_.insert(shares_.end(), offset.begin(), offset.end());
  }
  first_share_.push_back(static_cast<int>(shares_.size()));
}

std::vector<float> WindowDescriptor::compute(const cv::Mat& grey, cv::Point origin) const {
  const int w = options_.window;
  const cv::Rect window(origin, cv::Size(w, w));
  if ((window & cv::Rect(0, 0, grey.cols, grey.rows)) != window) {
    throw Error("hog: the frame window lies outside the image");
  }
  if (grey.type() != CV_8UC1) throw Error("hog: the frame must be 8-bit grey");

  // Per pixel two (magnitude share, bin) votes; a ROI view, so the border
  // gradients read the pixels around the window, as cv::HOGDescriptor does.
  cv::Mat grad, qangle;
  gradient_.computeGradient(grey(window), grad, qangle);

  const int n = options_.blocks_per_side(), cells = options_.cells_per_block_side(), bins = options_.bins;
  const int slots = n * cells;  // cell columns of all block columns
  const auto row_size = static_cast<size_t>(slots * bins);

  // rows[y][slot][bin]: the window's row y voted into each cell column, x weights applied.
  std::vector<float> rows(static_cast<size_t>(w) * row_size, 0.0f);
  for (int y = 0; y < w; ++y) {
    const float* g = grad.ptr<float>(y);
    const uchar* q = qangle.ptr<uchar>(y);
    float* row = &rows[static_cast<size_t>(y) * row_size];
    for (int x = 0; x < w; ++x) {
      const float g0 = g[2 * x], g1 = g[2 * x + 1];
      const int q0 = q[2 * x], q1 = q[2 * x + 1];
      for (int k = first_share_[static_cast<size_t>(x)]; k < first_share_[static_cast<size_t>(x) + 1]; ++k) {
        const Share& s = shares_[static_cast<size_t>(k)];
        float* cell = row + s.slot * bins;
        cell[q0] += g0 * s.weight;
        cell[q1] += g1 * s.weight;
      }
    }
  }

  // sums[row slot][column slot][bin]: the rows summed with the y weights.
  std::vector<float> sums(static_cast<size_t>(slots) * row_size, 0.0f);
  for (int y = 0; y < w; ++y) {
    const float* row = &rows[static_cast<size_t>(y) * row_size];
    for (int k = first_share_[static_cast<size_t>(y)]; k < first_share_[static_cast<size_t>(y) + 1]; ++k) {
      const Share& s = shares_[static_cast<size_t>(k)];
      float* out = &sums[static_cast<size_t>(s.slot) * row_size];
      for (size_t i = 0; i < row_size; ++i) out[i] += row[i] * s.weight;
    }
  }

  // OpenCV's order: block columns outer, block rows inner; in a block cell
  // column, cell row, bin.
  const auto block_size = static_cast<size_t>(options_.block_histogram_size());
  std::vector<float> out;
  out.reserve(static_cast<size_t>(options_.descriptor_size()));
  for (int bx = 0; bx < n; ++bx) {
    for (int by = 0; by < n; ++by) {
      const size_t start = out.size();
      for (int cx = 0; cx < cells; ++cx) {
        for (int cy = 0; cy < cells; ++cy) {
          const float* cell = &sums[static_cast<size_t>(by * cells + cy) * row_size +
                                    static_cast<size_t>((bx * cells + cx) * bins)];
          out.insert(out.end(), cell, cell + bins);
        }
      }
      normalise_l2hys(&out[start], block_size);
    }
  }
  return out;
}

std::vector<float> compute_window_descriptor(const cv::Mat& grey, cv::Point origin, const HogOptions& options) {
  return WindowDescriptor(options).compute(grey, origin);
}

}  // namespace hopnav
