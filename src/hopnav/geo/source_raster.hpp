#pragma once
// Private to geo/: an input raster of a map, located (GDAL's view of it and
// its CRS), and the geometry the map builder and the ingestion share.
#include <limits>
#include <opencv2/core.hpp>
#include <algorithm>
#include <string>
#include <vector>

#include "hopnav/geo/gdal_handles.hpp"
#include "hopnav/geo/georaster.hpp"
#include "hopnav/geo/map.hpp"
#include "hopnav/geo/map_options.hpp"

namespace hopnav {

struct SourceRaster {
  RasterInfo info;
  OGRSpatialReference crs;
};

// Every options.rasters entry, inspected (tile folders at the zoom for
// options.px_per_m). Raises hopnav::Error naming the file.
std::vector<SourceRaster> locate_sources(const MapOptions& options);

// The raster's outline (its edges sampled densely enough that a curved
// outline in another projection stays enclosed), in the CRS `to`.
std::vector<cv::Point2d> outline_in(const SourceRaster& r, const OGRSpatialReference& to);

// An axis-aligned box of points (x east or longitude, y north or latitude).
struct Bounds {
  double min_x = std::numeric_limits<double>::max(), max_x = -std::numeric_limits<double>::max();
  double min_y = std::numeric_limits<double>::max(), max_y = -std::numeric_limits<double>::max();
  void add(cv::Point2d p) {
    min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y), max_y = std::max(max_y, p.y);
  }
  Bounds clipped(const Bounds& o) const {
    return {std::max(min_x, o.min_x), std::min(max_x, o.max_x), std::max(min_y, o.min_y), std::min(max_y, o.max_y)};
  }
  Bounds grown(double margin) const { return {min_x - margin, max_x + margin, min_y - margin, max_y + margin}; }
  bool empty() const { return !(max_x > min_x && max_y > min_y); }
};

// The box of the raster's outline (outline_in) in the CRS `to`.
Bounds bounds_in(const SourceRaster& r, const OGRSpatialReference& to);

// The grid's local transverse Mercator CRS.
OGRSpatialReference local_crs(const MapGrid& grid);

// Ground size of one input pixel near its centre, in local metres.
double input_metres_per_pixel(const SourceRaster& r, const OGRSpatialReference& local);

// The GDAL resampling method for an input of this pixel size onto the grid.
std::string resampling_for(const MapOptions& options, double input_m_per_px, double grid_px_per_m);

}  // namespace hopnav
