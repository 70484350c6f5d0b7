#pragma once
#include <opencv2/core.hpp>

namespace hopnav {

// A similarity surface around its peak: the peak's value and its eight
// neighbours, one pixel apart (at(-1, -1) ... at(1, 1); at(0, 0) the peak).
struct PeakNeighbourhood {
  double value[3][3] = {};
  double& at(int dx, int dy) { return value[dy + 1][dx + 1]; }
  double at(int dx, int dy) const { return value[dy + 1][dx + 1]; }
};

// The covariance (px^2, x right, y down) of a correlation peak's place: the
// precision of template matching under noise (Förstner 1982; for a
// normalised correlation rho over n pixels it is (1 - rho) / n times the
// inverse of the surface's curvature at the peak). It counts noise only, not
// what changes between dates, and pixels as independent, which smoothing
// makes them not: UncertaintyOptions scales it. A direction in which the
// surface does not fall off (an edge along it, a flat window) gets
// max_variance_px2.
cv::Matx22d peak_covariance_px2(const PeakNeighbourhood& surface, double n_pixels, double max_variance_px2);

}  // namespace hopnav
