#pragma once
// Private to geo/: an input raster of a map, located (GDAL's view of it and
// its CRS), and the geometry the map builder and the ingestion share.
#include <opencv2/core.hpp>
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

// The grid's local transverse Mercator CRS.
OGRSpatialReference local_crs(const MapGrid& grid);

// Ground size of one input pixel near its centre, in local metres.
double input_metres_per_pixel(const SourceRaster& r, const OGRSpatialReference& local);

// The GDAL resampling method for an input of this pixel size onto the grid.
std::string resampling_for(const MapOptions& options, double input_m_per_px, double grid_px_per_m);

}  // namespace hopnav
