#pragma once
// Ground heights under a map: a DEM (or DSM) resampled onto a metric grid of
// the map's projection, so map-local (east, north) metres index it directly.
#include <opencv2/core.hpp>
#include <string>

#include "hopnav/geo/map.hpp"

namespace hopnav {

class Terrain {
 public:
  Terrain() = default;
  // `height_m`: CV_32F on `grid`, metres; cells with no data hold the mean of
  // the others (a DEM with holes must not put a cliff under the vehicle).
  Terrain(MapGrid grid, cv::Mat height_m);

  bool empty() const { return height_.empty(); }
  const MapGrid& grid() const { return grid_; }
  const cv::Mat& heights() const { return height_; }

  // Bilinear height at map-local (east, north) metres; the edge value beyond.
  double height_at(cv::Point2d east_north) const;
  // Mean height over the axis-aligned box of half-size `half_m` around a
  // point (clipped to the grid), from the integral image: O(1).
  double mean_around(cv::Point2d east_north, double half_m) const;
  // Highest minus lowest height over the same box (the relief under a footprint).
  double relief_around(cv::Point2d east_north, double half_m) const;
  // The mean height of the whole grid.
  double mean() const;
  // The same ground with every height `by_m` higher (a change of zero).
  Terrain raised(double by_m) const;
  double lowest() const { return lowest_; }
  double highest() const { return highest_; }

 private:
  cv::Rect box_cells(cv::Point2d east_north, double half_m) const;

  MapGrid grid_;
  cv::Mat height_;    // CV_32F
  cv::Mat integral_;  // CV_64F, (rows + 1) x (cols + 1)
  double lowest_ = 0.0, highest_ = 0.0;
};

// The grid ground heights are kept on: the map's, no finer than `px_per_m`
// (a DEM's posts are metres apart; finer cells only cost memory).
MapGrid terrain_grid(const MapGrid& map_grid, double px_per_m);

}  // namespace hopnav
