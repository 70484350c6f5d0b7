#include "hopnav/features/window_descriptor.hpp"

#include <opencv2/imgproc.hpp>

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
  if (!options_.gamma_correction) tabulate_votes();
}

void WindowDescriptor::tabulate_votes() {
  cv::Mat dx(1, kDifferences * kDifferences, CV_32F), dy(dx.size(), CV_32F);
  for (int j = 0; j < kDifferences; ++j) {
    for (int i = 0; i < kDifferences; ++i) {
      dx.at<float>(j * kDifferences + i) = static_cast<float>(i - kMaxDifference);
      dy.at<float>(j * kDifferences + i) = static_cast<float>(j - kMaxDifference);
    }
  }
  cv::Mat magnitude, angle;
  cv::cartToPolar(dx, dy, magnitude, angle, false);
  // computeGradient's binning, unsigned gradients (make_descriptor).
  const int bins = options_.bins;
  const auto angle_scale = static_cast<float>(bins / CV_PI);
  votes_by_difference_.resize(dx.total());
  for (size_t k = 0; k < dx.total(); ++k) {
    const float m = magnitude.at<float>(static_cast<int>(k));
    float a = angle.at<float>(static_cast<int>(k)) * angle_scale - 0.5f;
    int bin = cvFloor(a);
    a -= static_cast<float>(bin);
    if (bin < 0) bin += bins;
    else if (bin >= bins) bin -= bins;
    const int next = bin + 1 < bins ? bin + 1 : 0;
    votes_by_difference_[k] = {{m * (1.0f - a), m * a}, {static_cast<uchar>(bin), static_cast<uchar>(next)}};
  }
}

void WindowDescriptor::add_votes(const Votes& v, int x, float* row) const {
  const int bins = options_.bins;
  for (int k = first_share_[static_cast<size_t>(x)]; k < first_share_[static_cast<size_t>(x) + 1]; ++k) {
    const Share& s = shares_[static_cast<size_t>(k)];
    float* cell = row + s.slot * bins;
    cell[v.bin[0]] += v.share[0] * s.weight;
    cell[v.bin[1]] += v.share[1] * s.weight;
  }
}

void WindowDescriptor::accumulate_looked_up(const cv::Mat& window, float* rows) const {
  // Neighbours as computeGradient finds them: the pixels around the window
  // where the parent image has them, reflected (101) at its edges.
  const int w = options_.window;
  cv::Size whole;
  cv::Point offset;
  window.locateROI(whole, offset);
  std::vector<int> xmap(static_cast<size_t>(w) + 2), ymap(static_cast<size_t>(w) + 2);
  for (int i = -1; i <= w; ++i) {
    xmap[static_cast<size_t>(i + 1)] = cv::borderInterpolate(i + offset.x, whole.width, cv::BORDER_REFLECT_101) - offset.x;
    ymap[static_cast<size_t>(i + 1)] = cv::borderInterpolate(i + offset.y, whole.height, cv::BORDER_REFLECT_101) - offset.y;
  }
  const size_t row_size = row_floats();
  const auto step = static_cast<std::ptrdiff_t>(window.step[0]);
  for (int y = 0; y < w; ++y) {
    // Pointer arithmetic, not ptr(): rows outside the ROI are the parent's.
    const uchar* here = window.data + step * ymap[static_cast<size_t>(y + 1)];
    const uchar* above = window.data + step * ymap[static_cast<size_t>(y)];
    const uchar* below = window.data + step * ymap[static_cast<size_t>(y + 2)];
    float* row = rows + static_cast<size_t>(y) * row_size;
    for (int x = 0; x < w; ++x) {
      const int column = xmap[static_cast<size_t>(x + 1)];
      const int dx = here[xmap[static_cast<size_t>(x + 2)]] - here[xmap[static_cast<size_t>(x)]];
      const int dy = below[column] - above[column];
      add_votes(votes_by_difference_[static_cast<size_t>((dy + kMaxDifference) * kDifferences + dx + kMaxDifference)], x,
                row);
    }
  }
}

void WindowDescriptor::accumulate_from_opencv(const cv::Mat& window, float* rows) const {
  cv::Mat grad, qangle;  // per pixel two (magnitude share, bin) votes
  gradient_.computeGradient(window, grad, qangle);
  const int w = options_.window;
  const size_t row_size = row_floats();
  for (int y = 0; y < w; ++y) {
    const float* g = grad.ptr<float>(y);
    const uchar* q = qangle.ptr<uchar>(y);
    for (int x = 0; x < w; ++x) {
      const Votes v{{g[2 * x], g[2 * x + 1]}, {q[2 * x], q[2 * x + 1]}};
      add_votes(v, x, rows + static_cast<size_t>(y) * row_size);
    }
  }
}

std::vector<float> WindowDescriptor::compute(const cv::Mat& grey, cv::Point origin) const {
  const int w = options_.window;
  const cv::Rect window(origin, cv::Size(w, w));
  if ((window & cv::Rect(0, 0, grey.cols, grey.rows)) != window) {
    throw Error("hog: the frame window lies outside the image");
  }
  if (grey.type() != CV_8UC1) throw Error("hog: the frame must be 8-bit grey");

  const int n = options_.blocks_per_side(), cells = options_.cells_per_block_side(), bins = options_.bins;
  const int slots = n * cells;  // cell columns of all block columns
  const size_t row_size = row_floats();

  // rows[y][slot][bin]: the window's row y voted into each cell column, x
  // weights applied. A ROI view: border gradients read the pixels around it.
  std::vector<float> rows(static_cast<size_t>(w) * row_size, 0.0f);
  if (votes_by_difference_.empty()) {
    accumulate_from_opencv(grey(window), rows.data());
  } else {
    accumulate_looked_up(grey(window), rows.data());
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
