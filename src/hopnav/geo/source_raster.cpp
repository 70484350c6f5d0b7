#include "hopnav/geo/source_raster.hpp"

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {

// Footprint edges are sampled this densely so that the curved outline of a
// raster in another projection is still enclosed by the grid.
constexpr int kEdgeSamples = 16;
// An input finer than the grid by more than this is area-averaged.
constexpr double kAverageWhenFinerBy = 1.25;

SourceRaster locate(const std::string& path, double px_per_m) {
  SourceRaster r{inspect_raster(path, px_per_m), OGRSpatialReference()};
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

std::vector<cv::Point2d> transform_points(const SourceRaster& r, const OGRSpatialReference& to,
                                          std::vector<cv::Point2d> pts) {
  gdal::TransformPtr t = gdal::make_transform(r.crs, to);
  for (auto& p : pts) {
    if (!t->Transform(1, &p.x, &p.y)) {
      throw Error("geo: '" + r.info.path + "': footprint cannot be transformed to lat/lon");
    }
  }
  return pts;
}

}  // namespace

std::vector<SourceRaster> locate_sources(const MapOptions& options) {
  if (options.rasters.empty()) throw Error("geo: the map lists no rasters");
  std::vector<SourceRaster> inputs;
  for (const auto& path : options.rasters) inputs.push_back(locate(path, options.px_per_m));
  return inputs;
}

std::vector<cv::Point2d> outline_in(const SourceRaster& r, const OGRSpatialReference& to) {
  const RasterInfo& info = r.info;
  std::vector<cv::Point2d> pts;
  for (int i = 0; i <= kEdgeSamples; ++i) {
    const double t = static_cast<double>(i) / kEdgeSamples;
    pts.push_back(apply_geotransform(info.geotransform, t * info.width, 0));
    pts.push_back(apply_geotransform(info.geotransform, t * info.width, info.height));
    pts.push_back(apply_geotransform(info.geotransform, 0, t * info.height));
    pts.push_back(apply_geotransform(info.geotransform, info.width, t * info.height));
  }
  return transform_points(r, to, pts);
}

Bounds bounds_in(const SourceRaster& r, const OGRSpatialReference& to) {
  Bounds b;
  for (const auto& p : outline_in(r, to)) b.add(p);
  return b;
}

OGRSpatialReference local_crs(const MapGrid& grid) {
  OGRSpatialReference srs;
  srs.importFromProj4(grid.proj_definition().c_str());
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return srs;
}

double input_metres_per_pixel(const SourceRaster& r, const OGRSpatialReference& local) {
  const double c = r.info.width / 2.0, rr = r.info.height / 2.0;
  auto pts = transform_points(r, local,
                              {apply_geotransform(r.info.geotransform, c, rr),
                               apply_geotransform(r.info.geotransform, c + 1, rr),
                               apply_geotransform(r.info.geotransform, c, rr + 1)});
  const double dx = std::hypot(pts[1].x - pts[0].x, pts[1].y - pts[0].y);
  const double dy = std::hypot(pts[2].x - pts[0].x, pts[2].y - pts[0].y);
  return std::sqrt(dx * dy);
}

std::string resampling_for(const MapOptions& options, double input_m_per_px, double grid_px_per_m) {
  if (options.resampling != "auto") return options.resampling;
  const double finer_by = (1.0 / grid_px_per_m) / input_m_per_px;
  return finer_by > kAverageWhenFinerBy ? "average" : "bilinear";
}

}  // namespace hopnav
