#pragma once
#include <algorithm>

namespace hopnav {

// Offset of the vertex of the parabola through three equally spaced samples
// (at -1, 0, +1) from the middle one, clamped to +-0.5 sample. The middle
// sample must be the discrete extremum (minimum or maximum); a flat triple
// gives 0.
inline double parabola_vertex_offset(double left, double centre, double right) {
  const double curvature = left - 2.0 * centre + right;
  if (curvature == 0.0) return 0.0;
  return std::clamp(0.5 * (left - right) / curvature, -0.5, 0.5);
}

}  // namespace hopnav
