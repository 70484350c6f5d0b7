#include "hopnav/geo/map_builder.hpp"

#include "hopnav/geo/map_cache.hpp"

#include <gdal_utils.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <iomanip>
#include <sstream>

#include "hopnav/core/error.hpp"
#include "hopnav/geo/gdal_handles.hpp"
#include "hopnav/geo/georaster.hpp"

namespace hopnav {
namespace {

// Footprint edges are sampled this densely so that the curved outline of a
// raster in another projection is still enclosed by the grid.
constexpr int kEdgeSamples = 16;
// Percentiles of the linear stretch that brings >8-bit inputs to 8 bits:
// robust to a few saturated or dark outliers.
constexpr double kStretchLowPercent = 0.5;
constexpr double kStretchHighPercent = 99.5;
// An input finer than the grid by more than this is area-averaged.
constexpr double kAverageWhenFinerBy = 1.25;

struct Located {
  RasterInfo info;
  OGRSpatialReference crs;
};

Located locate(const std::string& path) {
  Located r{inspect_raster(path), OGRSpatialReference()};
  gdal::QuietErrors quiet;
  if (r.crs.importFromWkt(r.info.crs_wkt.c_str()) != OGRERR_NONE) {
    throw Error("geo: '" + path + "' has a CRS GDAL does not understand");
  }
  r.crs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return r;
}

cv::Point2d apply_geotransform(const std::array<double, 6>& gt, double col, double row) {
  return {gt[0] + gt[1] * col + gt[2] * row, gt[3] + gt[4] * col + gt[5] * row};
}

// Points along the raster's outer edge, in its own CRS.
std::vector<cv::Point2d> outline(const RasterInfo& info) {
  std::vector<cv::Point2d> pts;
  for (int i = 0; i <= kEdgeSamples; ++i) {
    const double t = static_cast<double>(i) / kEdgeSamples;
    pts.push_back(apply_geotransform(info.geotransform, t * info.width, 0));
    pts.push_back(apply_geotransform(info.geotransform, t * info.width, info.height));
    pts.push_back(apply_geotransform(info.geotransform, 0, t * info.height));
    pts.push_back(apply_geotransform(info.geotransform, info.width, t * info.height));
  }
  return pts;
}

std::vector<cv::Point2d> transform_points(const Located& r, const OGRSpatialReference& to,
                                          std::vector<cv::Point2d> pts) {
  gdal::TransformPtr t = gdal::make_transform(r.crs, to);
  for (auto& p : pts) {
    if (!t->Transform(1, &p.x, &p.y)) {
      throw Error("geo: '" + r.info.path + "': footprint cannot be transformed to lat/lon");
    }
  }
  return pts;
}

OGRSpatialReference local_crs(const MapGrid& grid) {
  OGRSpatialReference srs;
  srs.importFromProj4(grid.proj_definition().c_str());
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

// Ground size of one input pixel near its centre, in local metres.
double input_metres_per_pixel(const Located& r, const OGRSpatialReference& local) {
  const double c = r.info.width / 2.0, rr = r.info.height / 2.0;
  auto pts = transform_points(r, local,
                              {apply_geotransform(r.info.geotransform, c, rr),
                               apply_geotransform(r.info.geotransform, c + 1, rr),
                               apply_geotransform(r.info.geotransform, c, rr + 1)});
  const double dx = std::hypot(pts[1].x - pts[0].x, pts[1].y - pts[0].y);
  const double dy = std::hypot(pts[2].x - pts[0].x, pts[2].y - pts[0].y);
  return std::sqrt(dx * dy);
}

// A map of width x height grid pixels must fit options.max_megapixels, said
// before anything is allocated: a world file with a tiny pixel size (or a
// px_per_m far finer than the imagery) would otherwise ask for gigabytes.
void check_grid_size(double width, double height, const MapOptions& options) {
  const double megapixels = width * height / 1.0e6;
  if (width >= 1.0 && height >= 1.0 && megapixels <= options.max_megapixels) return;
  std::ostringstream msg;
  msg.precision(4);
  msg << "geo: a map grid of " << width << " x " << height << " px (" << megapixels
      << " Mpx) is not usable: it must be at least 1 x 1 and at most map.max_megapixels = "
      << options.max_megapixels << " Mpx; check the rasters' georeference or choose a coarser px_per_m";
  throw Error(msg.str());
}

std::string resampling_for(const MapOptions& options, double input_m_per_px, double grid_px_per_m) {
  if (options.resampling != "auto") return options.resampling;
  const double finer_by = (1.0 / grid_px_per_m) / input_m_per_px;
  return finer_by > kAverageWhenFinerBy ? "average" : "bilinear";
}

struct Warped {
  cv::Mat grey;   // CV_32F, input units
  cv::Mat valid;  // CV_8U 0/255
  cv::Mat bgr;    // CV_32FC3, input units, when the input has colour bands
};

Warped warp_onto_grid(const Located& r, const MapGrid& grid, const OGRSpatialReference& local,
                      const MapOptions& options) {
  gdal::QuietErrors quiet;
  GDALDatasetUniquePtr src = gdal::open_raster(r.info.path);
  if (!src) throw Error("geo: '" + r.info.path + "' cannot be reopened");

  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  const int bands = r.info.colour_bands + 1;  // + the destination alpha
  GDALDatasetUniquePtr dst(mem->Create("", grid.width, grid.height, bands, GDT_Float32, nullptr));
  if (!dst) throw Error("geo: cannot allocate a " + std::to_string(grid.width) + "x" +
                        std::to_string(grid.height) + " map");
  double gt[6] = {grid.origin_east, 1.0 / grid.px_per_m, 0.0, grid.origin_north, 0.0,
                  -1.0 / grid.px_per_m};
  dst->SetGeoTransform(gt);
  dst->SetSpatialRef(&local);

  // The PNG driver does not hand GDALWarp the .prj CRS; give it explicitly.
  const std::string method =
      resampling_for(options, input_metres_per_pixel(r, local), grid.px_per_m);
  std::vector<std::string> args = {"-r", method, "-dstalpha", "-wo", "DST_ALPHA_MAX=1",
                                   "-s_srs", r.info.crs_wkt};
  if (options.nodata) {
    std::ostringstream v;
    v << std::setprecision(17) << *options.nodata;
    args.insert(args.end(), {"-srcnodata", v.str()});
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  GDALWarpAppOptions* wopts = GDALWarpAppOptionsNew(argv.data(), nullptr);
  GDALDatasetH src_handle = GDALDataset::ToHandle(src.get());
  int usage_error = 0;
  GDALDatasetH out = GDALWarp(nullptr, GDALDataset::ToHandle(dst.get()), 1, &src_handle, wopts,
                              &usage_error);
  GDALWarpAppOptionsFree(wopts);
  if (out == nullptr || usage_error != 0) {
    throw Error("geo: '" + r.info.path + "' cannot be resampled onto the map grid: " +
                gdal::QuietErrors::last_message());
  }

  auto read_band = [&](int b) {
    cv::Mat m(grid.height, grid.width, CV_32F);
    if (dst->GetRasterBand(b)->RasterIO(GF_Read, 0, 0, grid.width, grid.height, m.data,
                                        grid.width, grid.height, GDT_Float32, 0, 0) != CE_None) {
      throw Error("geo: reading the resampled '" + r.info.path + "' failed");
    }
    return m;
  };
  Warped w;
  if (r.info.colour_bands >= 3) {
    // ITU-R BT.601 luma, as cv::cvtColor uses for RGB -> grey.
    const cv::Mat r = read_band(1), g = read_band(2), b = read_band(3);
    w.grey = 0.299f * r + 0.587f * g + 0.114f * b;
    if (options.colour) cv::merge(std::vector<cv::Mat>{b, g, r}, w.bgr);
  } else {
    w.grey = read_band(1);
  }
  cv::Mat alpha = read_band(bands);
  w.valid = alpha > 0.5f;
  return w;
}

// Value range of the valid pixels mapped linearly onto 0..255.
cv::Mat to_8bit(const cv::Mat& grey, const cv::Mat& valid, bool inputs_are_8bit) {
  cv::Mat out;
  if (inputs_are_8bit) {
    grey.convertTo(out, CV_8U);  // rounds and saturates
    return out;
  }
  std::vector<float> values;
  values.reserve(static_cast<size_t>(cv::countNonZero(valid)));
  for (int y = 0; y < grey.rows; ++y) {
    const float* g = grey.ptr<float>(y);
    const uchar* v = valid.ptr<uchar>(y);
    for (int x = 0; x < grey.cols; ++x) {
      if (v[x]) values.push_back(g[x]);
    }
  }
  if (values.empty()) return cv::Mat::zeros(grey.size(), CV_8U);
  auto percentile = [&](double p) {
    const size_t k = static_cast<size_t>(p / 100.0 * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
    return values[k];
  };
  const double lo = percentile(kStretchLowPercent);
  const double hi = std::max<double>(percentile(kStretchHighPercent), lo + 1e-6);
  grey.convertTo(out, CV_8U, 255.0 / (hi - lo), -lo * 255.0 / (hi - lo));
  return out;
}

Map compose(const std::vector<Located>& inputs, const MapGrid& grid, const MapOptions& options) {
  const OGRSpatialReference local = local_crs(grid);
  cv::Mat grey(grid.height, grid.width, CV_32F, cv::Scalar(0));
  cv::Mat valid(grid.height, grid.width, CV_8U, cv::Scalar(0));
  cv::Mat bgr;
  bool colour = options.colour;
  bool all_8bit = true;
  std::vector<std::string> sources;
  for (const auto& r : inputs) {
    Warped w = warp_onto_grid(r, grid, local, options);
    cv::Mat take = w.valid & ~valid;  // first listed input wins in overlaps
    w.grey.copyTo(grey, take);
    colour = colour && !w.bgr.empty();
    if (colour) {
      if (bgr.empty()) bgr = cv::Mat(grid.height, grid.width, CV_32FC3, cv::Scalar::all(0));
      w.bgr.copyTo(bgr, take);
    }
    valid |= w.valid;
    all_8bit = all_8bit && r.info.is_8bit;
    sources.push_back(r.info.path);
  }
  if (cv::countNonZero(valid) == 0) {
    throw Error("geo: no input raster covers the map grid");
  }
  grey.setTo(0, ~valid);
  Map map(grid, to_8bit(grey, valid, all_8bit), valid, sources);
  if (colour && all_8bit) {  // deeper colour inputs would need their own stretch: keep grey
    cv::Mat out;
    bgr.convertTo(out, CV_8UC3);
    map.set_colour(out);
  }
  return map;
}

std::vector<Located> locate_all(const MapOptions& options) {
  if (options.rasters.empty()) throw Error("geo: the map lists no rasters");
  std::vector<Located> inputs;
  for (const auto& path : options.rasters) inputs.push_back(locate(path));
  return inputs;
}

Map build_map_uncached(const MapOptions& options) {
  const std::vector<Located> inputs = locate_all(options);
  const OGRSpatialReference lonlat = gdal::wgs84_lonlat();

  double min_lon = std::numeric_limits<double>::max(), max_lon = -min_lon;
  double min_lat = min_lon, max_lat = -min_lon;
  for (const auto& r : inputs) {
    for (const auto& p : transform_points(r, lonlat, outline(r.info))) {
      min_lon = std::min(min_lon, p.x), max_lon = std::max(max_lon, p.x);
      min_lat = std::min(min_lat, p.y), max_lat = std::max(max_lat, p.y);
    }
  }
  MapGrid grid;
  grid.centre = {(min_lat + max_lat) / 2.0, (min_lon + max_lon) / 2.0};
  const OGRSpatialReference local = local_crs(grid);

  double finest = 0.0;
  double min_e = std::numeric_limits<double>::max(), max_e = -min_e;
  double min_n = min_e, max_n = -min_e;
  for (const auto& r : inputs) {
    finest = std::max(finest, 1.0 / input_metres_per_pixel(r, local));
    for (const auto& p : transform_points(r, local, outline(r.info))) {
      min_e = std::min(min_e, p.x), max_e = std::max(max_e, p.x);
      min_n = std::min(min_n, p.y), max_n = std::max(max_n, p.y);
    }
  }
  grid.px_per_m = options.px_per_m > 0.0 ? options.px_per_m : finest;
  grid.origin_east = min_e;
  grid.origin_north = max_n;
  const double width = std::ceil((max_e - min_e) * grid.px_per_m);
  const double height = std::ceil((max_n - min_n) * grid.px_per_m);
  check_grid_size(width, height, options);
  grid.width = static_cast<int>(width);
  grid.height = static_cast<int>(height);
  return compose(inputs, grid, options);
}

// The map from options.cache_file when it was made from the same inputs and
// options (and, when `grid` is given, on that grid), else built and cached.
// A colour map is not cached: the cache holds the grey raster only.
Map cached_map(const MapOptions& options, const MapGrid* grid, const std::function<Map()>& build) {
  const bool cached = !options.cache_file.empty() && !options.colour;
  if (cached) {
    auto map = load_map_cache(options.cache_file, map_cache_key(options));
    if (map && (!grid || map->grid() == *grid)) return std::move(*map);  // a cache on another grid is stale here
  }
  Map map = build();
  if (cached) write_map_cache(map, options.cache_file, map_cache_key(options));
  return map;
}
}  // namespace

Map build_map(const MapOptions& options) {
  return cached_map(options, nullptr, [&] { return build_map_uncached(options); });
}

Map build_map_on_grid(const MapOptions& options, const MapGrid& grid) {
  check_grid_size(grid.width, grid.height, options);
  return cached_map(options, &grid, [&] { return compose(locate_all(options), grid, options); });
}

}  // namespace hopnav

namespace hopnav {

double finest_input_px_per_m(const MapOptions& options, const MapGrid& grid) {
  const OGRSpatialReference local = local_crs(grid);
  double finest = 0.0;
  for (const auto& r : locate_all(options)) finest = std::max(finest, 1.0 / input_metres_per_pixel(r, local));
  return finest;
}

MapGrid rescaled_grid(const MapGrid& grid, double px_per_m) {
  if (!(px_per_m > 0.0)) throw Error("geo: a grid needs a positive px_per_m");
  MapGrid out = grid;
  out.px_per_m = px_per_m;
  const double width = std::ceil(grid.width / grid.px_per_m * px_per_m);
  const double height = std::ceil(grid.height / grid.px_per_m * px_per_m);
  // int is the grid's type: a size past it cannot be a grid at all (the
  // builder's own bound, max_megapixels, is checked when a map is built).
  constexpr double kLargestSide = std::numeric_limits<int>::max();
  if (!(width <= kLargestSide && height <= kLargestSide)) throw Error("geo: a rescaled grid would be too large");
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  return out;
}

}  // namespace hopnav
