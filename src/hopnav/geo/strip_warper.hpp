#pragma once
// Private to geo/: one source raster resampled onto (a strip of) the map grid
// by GDAL's warper.
#include <opencv2/core.hpp>
#include <string>

#include "hopnav/geo/map.hpp"
#include "hopnav/geo/map_options.hpp"
#include "hopnav/geo/source_raster.hpp"

namespace hopnav {

// A resampled 8-bit source alpha at least this high had only opaque source
// pixels behind it (255 less half a level of rounding).
inline constexpr float kOpaqueResampledAlpha = 254.5F;

// ITU-R BT.601 luma of float colour planes, as cv::cvtColor uses for RGB -> grey.
inline cv::Mat luma_of(const cv::Mat& red, const cv::Mat& green, const cv::Mat& blue) {
  return 0.299f * red + 0.587f * green + 0.114f * blue;
}

struct Warped {
  cv::Mat grey;   // CV_32F, input units (BT.601 luma of colour bands)
  cv::Mat valid;  // CV_8U 0/255
  cv::Mat bgr;    // CV_32FC3, input units, when the input has colour bands and options.colour
};

// `src` is r's dataset, open for the whole ingestion: its block cache keeps
// the source blocks (tiles) that the next strip needs again. Raises
// hopnav::Error naming the file when it cannot be read (truncated, damaged).
Warped warp_onto(const SourceRaster& r, GDALDataset* src, const MapGrid& grid, const OGRSpatialReference& local,
                 const MapOptions& options, const std::string& method);

}  // namespace hopnav
