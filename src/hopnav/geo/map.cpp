#include "hopnav/geo/map.hpp"

#include <limits>
#include <mutex>

#include <cmath>
#include <iomanip>
#include <sstream>

#include "hopnav/core/error.hpp"
#include "hopnav/geo/gdal_handles.hpp"

namespace hopnav {

std::string MapGrid::proj_definition() const {
  std::ostringstream s;
  s << std::setprecision(12) << "+proj=tmerc +lat_0=" << centre.lat << " +lon_0=" << centre.lon
    << " +k=1 +x_0=0 +y_0=0 +datum=WGS84 +units=m +no_defs";
  return s.str();
}

bool MapGrid::operator==(const MapGrid& o) const {
  return centre.lat == o.centre.lat && centre.lon == o.centre.lon && px_per_m == o.px_per_m &&
         width == o.width && height == o.height && origin_east == o.origin_east &&
         origin_north == o.origin_north;
}

// OGR coordinate transformations are not thread-safe; the map is shared by
// the localiser and the HTTP threads, so every use takes the lock.
struct Map::Projection {
  std::mutex mutex;
  gdal::TransformPtr to_lonlat;
  gdal::TransformPtr to_local;
};

Map::Map(MapGrid grid, cv::Mat grey, cv::Mat valid, std::vector<std::string> sources)
    : Map(grid, std::move(grey), std::move(valid), std::move(sources), nullptr) {}

Map::Map(MapGrid grid, cv::Mat grey, cv::Mat valid, std::vector<std::string> sources,
         std::shared_ptr<const void> storage)
    : grid_(grid),
      grey_(std::move(grey)),
      valid_(std::move(valid)),
      sources_(std::move(sources)),
      storage_(std::move(storage)) {
  if (grey_.type() != CV_8UC1 || grey_.cols != grid_.width || grey_.rows != grid_.height ||
      valid_.size() != grey_.size() || valid_.type() != CV_8UC1) {
    throw Error("geo: map image does not match its grid");
  }
  gdal::register_drivers_once();
  OGRSpatialReference local;
  if (local.importFromProj4(grid_.proj_definition().c_str()) != OGRERR_NONE) {
    throw Error("geo: cannot build the local projection " + grid_.proj_definition());
  }
  local.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  const OGRSpatialReference lonlat = gdal::wgs84_lonlat();
  projection_ = std::make_unique<Projection>();
  projection_->to_lonlat = gdal::make_transform(local, lonlat);
  projection_->to_local = gdal::make_transform(lonlat, local);
}

void Map::set_colour(cv::Mat bgr) {
  if (bgr.type() != CV_8UC3 || bgr.size() != grey_.size()) throw Error("geo: colour image does not match the map");
  colour_ = std::move(bgr);
}

void Map::set_levels(std::vector<PyramidLevel> levels) {
  for (const PyramidLevel& l : levels) {
    // Each halving rounds up: ceil(side / 2^k).
    const auto side = [&](int full) { return l.halvings >= 1 && l.halvings < 31 ? (full + (1 << l.halvings) - 1) >> l.halvings : -1; };
    if (l.grey.type() != CV_8UC1 || l.valid.type() != CV_8UC1 || l.valid.size() != l.grey.size() ||
        l.grey.cols != side(grey_.cols) || l.grey.rows != side(grey_.rows)) {
      throw Error("geo: a pyramid level does not match the map");
    }
  }
  levels_ = std::move(levels);
}

Map::~Map() = default;
Map::Map(Map&&) noexcept = default;
Map& Map::operator=(Map&&) noexcept = default;

cv::Point2d Map::pixel_to_local(cv::Point2d p) const {
  return {grid_.origin_east + (p.x + 0.5) / grid_.px_per_m,
          grid_.origin_north - (p.y + 0.5) / grid_.px_per_m};
}

cv::Point2d Map::local_to_pixel(cv::Point2d en) const {
  return {(en.x - grid_.origin_east) * grid_.px_per_m - 0.5,
          (grid_.origin_north - en.y) * grid_.px_per_m - 0.5};
}

LatLon Map::pixel_to_latlon(cv::Point2d pixel) const {
  cv::Point2d en = pixel_to_local(pixel);
  double x = en.x, y = en.y;
  std::lock_guard<std::mutex> lock(projection_->mutex);
  if (!projection_->to_lonlat->Transform(1, &x, &y)) {
    throw Error("geo: pixel cannot be projected to lat/lon");
  }
  return {y, x};
}

cv::Point2d Map::latlon_to_pixel(LatLon position) const {
  if (!std::isfinite(position.lat) || !std::isfinite(position.lon) || std::abs(position.lat) > 90.0) {
    throw Error("geo: invalid latitude/longitude");
  }
  double x = position.lon, y = position.lat;
  {
    std::lock_guard<std::mutex> lock(projection_->mutex);
    if (!projection_->to_local->Transform(1, &x, &y)) {
      throw Error("geo: lat/lon cannot be projected onto the map grid");
    }
  }
  return local_to_pixel({x, y});
}

std::vector<cv::Point2d> Map::latlon_to_pixels(const std::vector<LatLon>& positions) const {
  std::vector<double> x(positions.size()), y(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    x[i] = positions[i].lon;
    y[i] = positions[i].lat;
  }
  std::vector<int> ok(positions.size(), 0);
  {
    std::lock_guard<std::mutex> lock(projection_->mutex);
    projection_->to_local->Transform(static_cast<int>(positions.size()), x.data(), y.data(), nullptr, ok.data());
  }
  std::vector<cv::Point2d> pixels(positions.size());
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 0; i < positions.size(); ++i) pixels[i] = ok[i] ? local_to_pixel({x[i], y[i]}) : cv::Point2d(kNaN, kNaN);
  return pixels;
}

}  // namespace hopnav
