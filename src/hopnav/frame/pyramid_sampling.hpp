#pragma once
#include <Eigen/Core>
#include <cmath>

namespace hopnav {

// Sampling an image through a homography without aliasing: when each output
// pixel covers `ratio` >= 1.5 source pixels, sample a Gaussian-pyramid level
// of the source instead (each level halves it), which averages what the
// output pixel covers.
inline int pyramid_level_for(double ratio, int max_levels) {
  constexpr double kAliasingRatio = 1.5;
  int level = 0;
  while (level < max_levels && ratio / std::pow(2.0, level) >= kAliasingRatio) ++level;
  return level;
}

// Level-0 pixel -> level-L pixel: (p + 0.5) / 2^L - 0.5.
inline Eigen::Matrix3d to_pyramid_level(int level) {
  const double s = 1.0 / std::pow(2.0, level);
  Eigen::Matrix3d m;
  m << s, 0, 0.5 * s - 0.5, 0, s, 0.5 * s - 0.5, 0, 0, 1;
  return m;
}

}  // namespace hopnav
