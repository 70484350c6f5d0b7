#include "hopnav/geo/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"

namespace hopnav {

Terrain::Terrain(MapGrid grid, cv::Mat height_m) : grid_(grid), height_(std::move(height_m)) {
  if (height_.type() != CV_32F || height_.cols != grid_.width || height_.rows != grid_.height) {
    throw Error("terrain: heights must be CV_32F on the terrain grid");
  }
  cv::Mat finite = height_ == height_;  // NaN compares unequal to itself
  if (cv::countNonZero(finite) == 0) throw Error("terrain: no height is known");
  const double mean = cv::mean(height_, finite)[0];
  height_.setTo(mean, ~finite);
  cv::minMaxLoc(height_, &lowest_, &highest_);
  cv::integral(height_, integral_, CV_64F);
}

double Terrain::height_at(cv::Point2d en) const {
  // Cell centres sit at half-cell offsets from the outer corner.
  const double x = std::clamp((en.x - grid_.origin_east) * grid_.px_per_m - 0.5, 0.0, grid_.width - 1.0);
  const double y = std::clamp((grid_.origin_north - en.y) * grid_.px_per_m - 0.5, 0.0, grid_.height - 1.0);
  const int x0 = std::min(static_cast<int>(x), std::max(0, grid_.width - 2));
  const int y0 = std::min(static_cast<int>(y), std::max(0, grid_.height - 2));
  const int x1 = std::min(x0 + 1, grid_.width - 1), y1 = std::min(y0 + 1, grid_.height - 1);
  const double fx = x - x0, fy = y - y0;
  const float* r0 = height_.ptr<float>(y0);
  const float* r1 = height_.ptr<float>(y1);
  return (r0[x0] * (1 - fx) + r0[x1] * fx) * (1 - fy) + (r1[x0] * (1 - fx) + r1[x1] * fx) * fy;
}

cv::Rect Terrain::box_cells(cv::Point2d en, double half_m) const {
  const double cx = (en.x - grid_.origin_east) * grid_.px_per_m, cy = (grid_.origin_north - en.y) * grid_.px_per_m;
  const double half = std::max(0.5, half_m * grid_.px_per_m);
  const int x0 = static_cast<int>(std::floor(cx - half)), x1 = static_cast<int>(std::ceil(cx + half));
  const int y0 = static_cast<int>(std::floor(cy - half)), y1 = static_cast<int>(std::ceil(cy + half));
  cv::Rect box = cv::Rect(x0, y0, std::max(1, x1 - x0), std::max(1, y1 - y0)) & cv::Rect(0, 0, grid_.width, grid_.height);
  if (box.empty()) {
    // Off the grid: the nearest edge cell.
    const int x = std::clamp(static_cast<int>(cx), 0, grid_.width - 1), y = std::clamp(static_cast<int>(cy), 0, grid_.height - 1);
    box = cv::Rect(x, y, 1, 1);
  }
  return box;
}

double Terrain::mean_around(cv::Point2d en, double half_m) const {
  const cv::Rect b = box_cells(en, half_m);
  const double sum = integral_.at<double>(b.y, b.x) + integral_.at<double>(b.y + b.height, b.x + b.width) -
                     integral_.at<double>(b.y, b.x + b.width) - integral_.at<double>(b.y + b.height, b.x);
  return sum / b.area();
}

double Terrain::mean() const { return integral_.at<double>(grid_.height, grid_.width) / height_.total(); }

Terrain Terrain::raised(double by_m) const { return Terrain(grid_, cv::Mat(height_ + by_m)); }

double Terrain::relief_around(cv::Point2d en, double half_m) const {
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(height_(box_cells(en, half_m)), &lo, &hi);
  return hi - lo;
}

MapGrid terrain_grid(const MapGrid& map_grid, double px_per_m) {
  if (map_grid.px_per_m <= px_per_m) return map_grid;
  MapGrid g = map_grid;
  g.px_per_m = px_per_m;
  const double width_m = map_grid.width / map_grid.px_per_m, height_m = map_grid.height / map_grid.px_per_m;
  g.width = std::max(2, static_cast<int>(std::ceil(width_m * px_per_m)));
  g.height = std::max(2, static_cast<int>(std::ceil(height_m * px_per_m)));
  return g;
}

}  // namespace hopnav
