#pragma once
#include <opencv2/core.hpp>

#include "hopnav/geo/map.hpp"
#include "hopnav/geo/terrain.hpp"
#include "hopnav/sim/scenario.hpp"

namespace hopnav {

// Tree crowns as a height field (documented as an approximation wherever it
// is used): on `grid`, the cells whose world imagery is among the darkest
// `share` of it and greenish (excess green 2G - R - B above 0) stand
// `height_m` above the ground, rounded by a Gaussian of `smooth_m`. Needs
// colour world imagery on the map's extent.
cv::Mat canopy_heights(const Map& world, const MapGrid& grid, const CanopyOptions& options);

// What the camera sees: `ground` (null: flat at 0) plus `canopy` (CV_32F on
// `grid`), on `grid`.
Terrain surface_with_canopy(const Terrain* ground, const MapGrid& grid, const cv::Mat& canopy);

// The share of `canopy`'s cells above half of `height_m`.
double canopy_cover(const cv::Mat& canopy, double height_m);

}  // namespace hopnav
