#include "hopnav/features/hog_lookup.hpp"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"
#include "hopnav/features/hog_weights.hpp"

namespace hopnav {

cv::Rect validated_hog_area(const cv::Mat& grey_map, const HogOptions& options, cv::Rect area) {
  options.validate();
  if (grey_map.type() != CV_8UC1) throw Error("hog: the map must be 8-bit grey");
  const cv::Rect whole(0, 0, grey_map.cols, grey_map.rows);
  const cv::Rect resolved = area.area() > 0 ? area : whole;
  if ((resolved & whole) != resolved) throw Error("hog: the tabulated area lies outside the map");
  if (resolved.width < options.window || resolved.height < options.window) {
    throw Error("hog: the map (or tabulated area) is smaller than one window");
  }
  return resolved;
}

HogLookupTable::HogLookupTable(const cv::Mat& grey_map, const HogOptions& options, cv::Rect area)
    : options_(options), area_(validated_hog_area(grey_map, options, area)) {
  const auto start = std::chrono::steady_clock::now();
  const cv::Mat region = grey_map(area_);  // a view: borders read the pixels around it
  const int block = options_.block, bins = options_.bins;
  const int cells = options_.cells_per_block_side();
  block_cols_ = region.cols - block + 1;
  block_rows_ = region.rows - block + 1;
  block_size_ = static_cast<size_t>(options_.block_histogram_size());

  const cv::HOGDescriptor hog = options_.make_descriptor();
  cv::Mat grad, qangle;  // per pixel: two (magnitude share, bin) votes
  hog.computeGradient(region, grad, qangle);

  // One vote image per orientation bin.
  std::vector<cv::Mat> votes(static_cast<size_t>(bins));
  for (auto& v : votes) v = cv::Mat::zeros(region.size(), CV_32F);
  for (int y = 0; y < region.rows; ++y) {
    const float* g = grad.ptr<float>(y);
    const uchar* q = qangle.ptr<uchar>(y);
    for (int x = 0; x < region.cols; ++x) {
      votes[q[2 * x]].ptr<float>(y)[x] += g[2 * x];
      votes[q[2 * x + 1]].ptr<float>(y)[x] += g[2 * x + 1];
    }
  }

  const std::vector<std::vector<float>> weights = hog_axis_weights(options_);
  std::vector<cv::Mat> kernels;  // kernel of cell c, both axes
  for (const auto& w : weights) kernels.push_back(cv::Mat(w, true));
  const cv::Mat one = cv::Mat::ones(1, 1, CV_32F);

  blocks_.assign(static_cast<size_t>(block_cols_) * block_rows_ * block_size_, 0.0f);
  for (int b = 0; b < bins; ++b) {
    for (int cx = 0; cx < cells; ++cx) {
      // Anchor (0, 0): output(x, y) sums the block whose top-left is (x, y).
      cv::Mat across;
      cv::sepFilter2D(votes[static_cast<size_t>(b)], across, CV_32F, kernels[static_cast<size_t>(cx)],
                      one, cv::Point(0, 0), 0, cv::BORDER_CONSTANT);
      for (int cy = 0; cy < cells; ++cy) {
        cv::Mat both;
        cv::sepFilter2D(across, both, CV_32F, one, kernels[static_cast<size_t>(cy)],
                        cv::Point(0, 0), 0, cv::BORDER_CONSTANT);
        // OpenCV's in-block order: cell column, cell row, bin.
        const size_t k = static_cast<size_t>((cx * cells + cy) * bins + b);
        for (int y = 0; y < block_rows_; ++y) {
          const float* src = both.ptr<float>(y);
          float* dst = &blocks_[static_cast<size_t>(y) * block_cols_ * block_size_ + k];
          for (int x = 0; x < block_cols_; ++x) dst[static_cast<size_t>(x) * block_size_] = src[x];
        }
      }
    }
  }
  block_sums_.resize(2 * blocks_.size() / block_size_);
  for (size_t i = 0, k = 0; i < blocks_.size(); i += block_size_, k += 2) {
    normalise_l2hys(&blocks_[i], block_size_);
    float sum = 0.0f, sum2 = 0.0f;
    for (size_t j = 0; j < block_size_; ++j) sum += blocks_[i + j], sum2 += blocks_[i + j] * blocks_[i + j];
    block_sums_[k] = sum;
    block_sums_[k + 1] = sum2;
  }
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<float> HogLookupTable::descriptor(int x, int y) const {
  if (!contains_window(x, y)) throw Error("hog: window outside the map");
  std::vector<float> out;
  out.reserve(static_cast<size_t>(options_.descriptor_size()));
  const int n = options_.blocks_per_side();
  for (int bx = 0; bx < n; ++bx) {    // OpenCV: block columns outer,
    for (int by = 0; by < n; ++by) {  // block rows inner
      const float* h = block(x + bx * options_.stride, y + by * options_.stride);
      out.insert(out.end(), h, h + block_size_);
    }
  }
  return out;
}

}  // namespace hopnav
