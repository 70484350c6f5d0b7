#include "hopnav/features/hog_weights.hpp"

#include <algorithm>
#include <cmath>

namespace hopnav {
namespace {

// Weight of pixel offset j (0..block-1) within a block into cell c along one
// axis: OpenCV's bilinear interpolation between cell centres; offsets beyond
// the outermost cell centres keep only their share of the nearest cell.
float cell_weight(int c, int j, int cell, int cells) {
  const float t = (static_cast<float>(j) + 0.5f) / static_cast<float>(cell) - 0.5f;
  const int i0 = static_cast<int>(std::floor(t));
  const float f = t - static_cast<float>(i0);
  float w = 0.0f;
  if (c == i0 && i0 >= 0 && i0 < cells) w += 1.0f - f;
  if (c == i0 + 1 && i0 + 1 < cells) w += f;
  return w;
}

// The separable factor of OpenCV's per-block Gaussian, exp(-(j - block/2)^2 * scale).
float gaussian_weight(int j, int block, float scale) {
  const float d = static_cast<float>(j) - static_cast<float>(block) * 0.5f;
  return std::exp(-(d * d) * scale);
}

}  // namespace

std::vector<std::vector<float>> hog_axis_weights(const HogOptions& options) {
  const double sigma = options.make_descriptor().getWinSigma();
  const auto scale = static_cast<float>(1.0 / (sigma * sigma * 2.0));
  const int cells = options.cells_per_block_side();
  std::vector<std::vector<float>> weights(static_cast<size_t>(cells), std::vector<float>(static_cast<size_t>(options.block)));
  for (int c = 0; c < cells; ++c) {
    for (int j = 0; j < options.block; ++j) {
      weights[static_cast<size_t>(c)][static_cast<size_t>(j)] =
          gaussian_weight(j, options.block, scale) * cell_weight(c, j, options.cell, cells);
    }
  }
  return weights;
}

void normalise_l2hys(float* histogram, size_t size) {
  const auto threshold = static_cast<float>(HogOptions::kL2HysThreshold);
  float sum = 0.0f;
  for (size_t i = 0; i < size; ++i) sum += histogram[i] * histogram[i];
  float scale = 1.0f / (std::sqrt(sum) + static_cast<float>(size) * 0.1f);
  sum = 0.0f;
  for (size_t i = 0; i < size; ++i) {
    histogram[i] = std::min(histogram[i] * scale, threshold);
    sum += histogram[i] * histogram[i];
  }
  scale = 1.0f / (std::sqrt(sum) + 1e-3f);
  for (size_t i = 0; i < size; ++i) histogram[i] *= scale;
}

}  // namespace hopnav
