#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace hopnav {

// The element of rank size/2 (the upper median for even sizes); NaN when empty.
inline double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Nearest-rank percentile (p in 0..100); 0 when empty.
inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())) - 1));
  return v[k];
}

}  // namespace hopnav
