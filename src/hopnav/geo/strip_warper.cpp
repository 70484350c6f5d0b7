#include "hopnav/geo/strip_warper.hpp"

#include <gdal_utils.h>

#include <algorithm>
#include <iomanip>
#include <sstream>
#include <vector>

#include "hopnav/core/error.hpp"

namespace hopnav {
Warped warp_onto(const SourceRaster& r, GDALDataset* src, const MapGrid& grid, const OGRSpatialReference& local,
                 const MapOptions& options, const std::string& method) {
  gdal::QuietErrors quiet;
  gdal::ThreadErrors workers;
  const auto what_failed = [&] {
    const std::string own = gdal::QuietErrors::last_message();
    return own.empty() ? workers.first_failure() : own;
  };
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  // A source alpha band would send GDAL's warper down its general kernel
  // (per-pixel source density: 3-5x slower on MBTiles and tile folders).
  // It is warped as a plain band instead, and a map pixel is data where every
  // source pixel behind it was (warped alpha at full): a pixel next to no
  // data, which would mix the 0 behind it into its value, is no data itself.
  // Sources without alpha get the warper's own destination alpha.
  const bool source_alpha = r.info.has_alpha;
  const int bands = r.info.colour_bands + 1;  // + the warped source alpha or the destination alpha
  GDALDatasetUniquePtr dst(mem->Create("", grid.width, grid.height, bands, GDT_Float32, nullptr));
  if (!dst) throw Error("geo: cannot allocate a " + std::to_string(grid.width) + "x" + std::to_string(grid.height) + " strip");
  double gt[6] = {grid.origin_east, 1.0 / grid.px_per_m, 0.0, grid.origin_north, 0.0, -1.0 / grid.px_per_m};
  dst->SetGeoTransform(gt);
  dst->SetSpatialRef(&local);

  // The PNG driver does not hand GDALWarp the .prj CRS; give it explicitly.
  std::vector<std::string> args = {"-r", method, "-s_srs", r.info.crs_wkt, "-multi", "-wo", "NUM_THREADS=ALL_CPUS"};
  if (source_alpha) {
    args.emplace_back("-nosrcalpha");
  } else {
    args.insert(args.end(), {"-dstalpha", "-wo", "DST_ALPHA_MAX=1"});
  }
  if (options.nodata) {
    std::ostringstream v;
    v << std::setprecision(17) << *options.nodata;
    args.insert(args.end(), {"-srcnodata", v.str()});
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  GDALWarpAppOptions* wopts = GDALWarpAppOptionsNew(argv.data(), nullptr);
  GDALDatasetH src_handle = GDALDataset::ToHandle(src);
  int usage_error = 0;
  GDALDatasetH out = GDALWarp(nullptr, GDALDataset::ToHandle(dst.get()), 1, &src_handle, wopts, &usage_error);
  GDALWarpAppOptionsFree(wopts);
  if (out == nullptr || usage_error != 0) {
    throw Error("geo: '" + r.info.path + "' cannot be resampled onto the map grid (truncated or damaged?): " + what_failed());
  }
  auto read_band = [&](int b) {
    cv::Mat m(grid.height, grid.width, CV_32F);
    if (dst->GetRasterBand(b)->RasterIO(GF_Read, 0, 0, grid.width, grid.height, m.data, grid.width, grid.height,
                                        GDT_Float32, 0, 0) != CE_None) {
      throw Error("geo: '" + r.info.path + "' cannot be read (truncated or damaged?): " + what_failed());
    }
    return m;
  };
  Warped w;
  if (r.info.colour_bands >= 3) {
    const cv::Mat red = read_band(1), green = read_band(2), blue = read_band(3);
    w.grey = luma_of(red, green, blue);
    if (options.colour) cv::merge(std::vector<cv::Mat>{blue, green, red}, w.bgr);
  } else {
    w.grey = read_band(1);
  }
  // Full alpha: 255 in the source's units less half a level of rounding (as
  // the remapper's test), 1 for the warper's own.
  const cv::Mat alpha = read_band(bands);
  w.valid = source_alpha ? alpha >= kOpaqueResampledAlpha : alpha > 0.5f;
  if (const std::string failure = what_failed(); CPLGetLastErrorType() >= CE_Failure || !workers.first_failure().empty()) {
    // GDALWarp reports a source block it could not read but may carry on.
    throw Error("geo: '" + r.info.path + "' cannot be read (truncated or damaged?): " + failure);
  }
  return w;
}

}  // namespace hopnav
