#include "hopnav/features/descriptor_distance.hpp"

#include <algorithm>
#include <cmath>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {

// Eight independent partial sums: a single running sum is one long chain of
// dependent adds the compiler may not reorder (no -ffast-math), so it runs at
// the adder's latency; eight lanes become SIMD multiply-adds (the distance
// is most of a particle search's time).
constexpr size_t kDotLanes = 8;

float dot(const float* a, const float* b, size_t n) {
  float lanes[kDotLanes] = {};
  size_t i = 0;
  for (; i + kDotLanes <= n; i += kDotLanes) {
    for (size_t k = 0; k < kDotLanes; ++k) lanes[k] += a[i + k] * b[i + k];
  }
  float s = 0.0f;
  for (; i < n; ++i) s += a[i] * b[i];
  for (size_t k = 0; k < kDotLanes; ++k) s += lanes[k];
  return s;
}

double distance_from_sums(double n, double sum_a, double sum_a2, double sum_b, double sum_b2,
                          double sum_ab) {
  const double var_a = n * sum_a2 - sum_a * sum_a;
  const double var_b = n * sum_b2 - sum_b * sum_b;
  if (var_a <= 0.0 || var_b <= 0.0) return 1.0;  // a flat descriptor matches nothing
  const double r = (n * sum_ab - sum_a * sum_b) / std::sqrt(var_a * var_b);
  return 1.0 - std::clamp(r, 0.0, 1.0);
}

}  // namespace

FrameDescriptor::FrameDescriptor(std::vector<float> v) : values(std::move(v)) {
  for (float x : values) sum += x, sum_squares += static_cast<double>(x) * x;
}

double hog_distance(const FrameDescriptor& a, const FrameDescriptor& b) {
  if (a.values.size() != b.values.size() || a.values.empty()) {
    throw Error("hog: descriptors of different layouts cannot be compared");
  }
  return distance_from_sums(static_cast<double>(a.values.size()), a.sum, a.sum_squares, b.sum,
                            b.sum_squares, dot(a.values.data(), b.values.data(), a.values.size()));
}

double hog_distance_at(const HogLookupTable& table, int x, int y, const FrameDescriptor& frame) {
  const HogOptions& o = table.options();
  const size_t block_size = static_cast<size_t>(o.block_histogram_size());
  const int n = o.blocks_per_side();
  if (frame.values.size() != static_cast<size_t>(o.descriptor_size())) {
    throw Error("hog: frame descriptor does not match the map's HOG layout");
  }
  double sum_ab = 0.0, sum_a = 0.0, sum_a2 = 0.0;
  const float* f = frame.values.data();
  for (int bx = 0; bx < n; ++bx) {
    for (int by = 0; by < n; ++by, f += block_size) {
      const int px = x + bx * o.stride, py = y + by * o.stride;
      sum_ab += dot(table.block(px, py), f, block_size);
      sum_a += table.block_sum(px, py);
      sum_a2 += table.block_sum_squares(px, py);
    }
  }
  return distance_from_sums(static_cast<double>(frame.values.size()), sum_a, sum_a2, frame.sum,
                            frame.sum_squares, sum_ab);
}

}  // namespace hopnav
