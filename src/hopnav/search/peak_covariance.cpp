#include "hopnav/search/peak_covariance.hpp"

#include <algorithm>
#include <cmath>

namespace hopnav {
namespace {
// Correlation peaks are below 1; one at 1 (identical images) still has a
// place known only to the surface's sampling.
constexpr double kLeastMisfit = 1e-3;
}  // namespace

cv::Matx22d peak_covariance_px2(const PeakNeighbourhood& s, double n_pixels, double max_variance_px2) {
  const cv::Matx22d widest(max_variance_px2, 0.0, 0.0, max_variance_px2);
  if (n_pixels <= 0.0) return widest;
  const double peak = s.at(0, 0);
  // The surface's negative Hessian by central differences.
  const double xx = 2.0 * peak - s.at(-1, 0) - s.at(1, 0);
  const double yy = 2.0 * peak - s.at(0, -1) - s.at(0, 1);
  const double xy = -(s.at(1, 1) - s.at(1, -1) - s.at(-1, 1) + s.at(-1, -1)) / 4.0;
  const double misfit = std::max(kLeastMisfit, 1.0 - std::min(peak, 1.0)) / n_pixels;
  // Eigen-decomposition of the 2 x 2 symmetric curvature; each direction's
  // variance is misfit / curvature, bounded by max_variance_px2.
  const double mean = (xx + yy) / 2.0, half_gap = std::hypot((xx - yy) / 2.0, xy);
  const double curvature[2] = {mean + half_gap, mean - half_gap};
  const double angle = 0.5 * std::atan2(2.0 * xy, xx - yy);
  const cv::Vec2d axis[2] = {{std::cos(angle), std::sin(angle)}, {-std::sin(angle), std::cos(angle)}};
  cv::Matx22d c = cv::Matx22d::zeros();
  for (int k = 0; k < 2; ++k) {
    const double variance =
        curvature[k] > misfit / max_variance_px2 ? misfit / curvature[k] : max_variance_px2;
    c += variance * (axis[k] * axis[k].t());
  }
  return c;
}

}  // namespace hopnav
