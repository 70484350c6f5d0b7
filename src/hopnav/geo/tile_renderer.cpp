#include "hopnav/geo/tile_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace hopnav {
namespace {
constexpr double kWebMercatorEquator = 2.0 * M_PI * 6378137.0;  // m
constexpr int kOverZoom = 2;     // levels past the map's resolution still served
constexpr int kMaxZoom = 24;     // no slippy map goes further
}  // namespace

LatLon TileRenderer::latlon_of(int z, int x, int y, double px, double py) {
  const double n = std::ldexp(1.0, z) * kTileSize;
  const double gx = x * static_cast<double>(kTileSize) + px, gy = y * static_cast<double>(kTileSize) + py;
  const double lon = gx / n * 360.0 - 180.0;
  const double lat = std::atan(std::sinh(M_PI * (1.0 - 2.0 * gy / n))) * 180.0 / M_PI;
  return {lat, lon};
}

std::pair<int, int> TileRenderer::tile_of(const LatLon& p, int z) {
  const double n = std::ldexp(1.0, z);
  const double lat = p.lat * M_PI / 180.0;
  const int x = static_cast<int>(std::floor((p.lon + 180.0) / 360.0 * n));
  const int y = static_cast<int>(std::floor((1.0 - std::asinh(std::tan(lat)) / M_PI) / 2.0 * n));
  return {x, y};
}

TileRenderer::TileRenderer(const Map& map, size_t cache_tiles) : map_(map), capacity_(cache_tiles) {
  const double w = map.width(), h = map.height();
  south_ = 90, north_ = -90, west_ = 180, east_ = -180;
  for (const cv::Point2d corner : {cv::Point2d(-0.5, -0.5), cv::Point2d(w - 0.5, -0.5), cv::Point2d(-0.5, h - 0.5),
                                   cv::Point2d(w - 0.5, h - 0.5)}) {
    const LatLon c = map.pixel_to_latlon(corner);
    south_ = std::min(south_, c.lat), north_ = std::max(north_, c.lat);
    west_ = std::min(west_, c.lon), east_ = std::max(east_, c.lon);
  }
  // Ground metres per tile pixel at zoom z: equator / (256 * 2^z) * cos(lat).
  const double lat = 0.5 * (south_ + north_) * M_PI / 180.0;
  const double metres_per_px = 1.0 / map.px_per_m();
  native_zoom_ = std::clamp(static_cast<int>(std::lround(std::log2(kWebMercatorEquator * std::cos(lat) /
                                                                    (kTileSize * metres_per_px)))),
                            0, kMaxZoom);
  max_zoom_ = std::min(kMaxZoom, native_zoom_ + kOverZoom);
  const double map_tiles = std::max(w, h) / kTileSize;  // tiles across at the native zoom
  min_zoom_ = std::max(0, native_zoom_ - static_cast<int>(std::ceil(std::log2(std::max(1.0, map_tiles)))) - 1);
}

bool TileRenderer::valid(int z, int x, int y) const {
  if (z < min_zoom_ || z > max_zoom_) return false;
  const int n = 1 << z;
  return x >= 0 && y >= 0 && x < n && y < n;
}

std::optional<std::string> TileRenderer::png(int z, int x, int y) {
  const LatLon nw = latlon_of(z, x, y, 0, 0), se = latlon_of(z, x, y, kTileSize, kTileSize);
  if (se.lat > north_ || nw.lat < south_ || nw.lon > east_ || se.lon < west_) return std::nullopt;
  const Key key{z, x, y};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = index_.find(key); it != index_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second);
      return it->second->second;
    }
  }
  std::string tile = render(z, x, y);  // outside the lock: tiles render in parallel
  std::lock_guard<std::mutex> lock(mutex_);
  if (index_.count(key) == 0) {
    lru_.emplace_front(key, tile);
    index_[key] = lru_.begin();
    while (lru_.size() > capacity_) {
      index_.erase(lru_.back().first);
      lru_.pop_back();
    }
  }
  return tile;
}

std::string TileRenderer::render(int z, int x, int y) const {
  std::vector<LatLon> positions;
  positions.reserve(kTileSize * kTileSize);
  for (int py = 0; py < kTileSize; ++py) {
    for (int px = 0; px < kTileSize; ++px) positions.push_back(latlon_of(z, x, y, px + 0.5, py + 0.5));
  }
  const std::vector<cv::Point2d> pixels = map_.latlon_to_pixels(positions);
  cv::Mat map_x(kTileSize, kTileSize, CV_32FC1), map_y(kTileSize, kTileSize, CV_32FC1);
  for (int i = 0; i < kTileSize * kTileSize; ++i) {
    const bool ok = std::isfinite(pixels[i].x) && std::isfinite(pixels[i].y);
    map_x.at<float>(i / kTileSize, i % kTileSize) = ok ? static_cast<float>(pixels[i].x) : -1e6f;
    map_y.at<float>(i / kTileSize, i % kTileSize) = ok ? static_cast<float>(pixels[i].y) : -1e6f;
  }
  cv::Mat image, valid;
  const cv::Mat& source = map_.colour().empty() ? map_.grey() : map_.colour();
  cv::remap(source, image, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  cv::remap(map_.valid(), valid, map_x, map_y, cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::Mat bgra;
  cv::cvtColor(image, bgra, image.channels() == 1 ? cv::COLOR_GRAY2BGRA : cv::COLOR_BGR2BGRA);
  std::vector<cv::Mat> channels;
  cv::split(bgra, channels);
  channels[3] = valid;  // no data: transparent
  cv::merge(channels, bgra);
  std::vector<uchar> png;
  cv::imencode(".png", bgra, png);
  return std::string(png.begin(), png.end());
}

}  // namespace hopnav
