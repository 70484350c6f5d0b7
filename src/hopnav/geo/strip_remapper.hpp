#pragma once
// Private to geo/: one source raster resampled bilinearly onto (a strip of)
// the map grid by OpenCV's remap, for web tiles (spherical Mercator: MBTiles,
// GeoPackage tiles, tile folders). GDAL's warper takes its general kernel for
// them, 4-5x the time of reading and decoding them (four bands of RGBA
// tiles); here their pixels' places are transformed exactly on a sparse
// lattice and interpolated between (as GDAL's approximate transformer does),
// and the pixels resampled by cv::remap. Other projections (UTM scenes) would
// gain alike, but their maps would move by the two resamplers' differences
// (GDAL's approximate transformer places a pixel to 1/8 px, remap to 1/32),
// and every figure of the standard flights is measured on maps of UTM
// scenes resampled by GDAL: they stay with it until those are re-measured.
#include <string>

#include "hopnav/geo/map_options.hpp"
#include "hopnav/geo/source_raster.hpp"
#include "hopnav/geo/strip_warper.hpp"

namespace hopnav {

// Whether the CRS is spherical Mercator (EPSG:3857).
bool is_web_mercator(const OGRSpatialReference& crs);

// Whether remap_onto resamples this input as warp_onto would: web tiles, bilinear, no
// no-data value (given or declared: GDAL leaves such pixels out of each
// interpolation, remap cannot) and no mask of its own besides an alpha band,
// 1-4 bands, and not finer than the map by more than a little
// (`source_finer_by`: map pixel size over source pixel size), since remap
// reads the source at its own resolution.
bool can_remap(const SourceRaster& r, GDALDataset* src, const MapOptions& options, const std::string& method,
               double source_finer_by);

// warp_onto's result by remap: a map pixel's value is the bilinear
// interpolation of the source at its centre (edge pixels repeated at the
// raster's border), and it is data where its centre lies on the raster and,
// with a source alpha band, every source pixel behind it is opaque. Raises
// hopnav::Error naming the file when it cannot be read.
Warped remap_onto(const SourceRaster& r, GDALDataset* src, const MapGrid& grid, const OGRSpatialReference& local,
                  const MapOptions& options);

}  // namespace hopnav
