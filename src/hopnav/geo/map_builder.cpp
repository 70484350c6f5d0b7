#include "hopnav/geo/map_builder.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_cache.hpp"
#include "hopnav/geo/map_ingest.hpp"
#include "hopnav/geo/source_raster.hpp"

namespace hopnav {
namespace {

// A map grid of width x height pixels must fit options.max_megapixels, said
// before anything is allocated: a world file with a tiny pixel size (or a
// px_per_m far finer than the imagery) would otherwise ask for gigabytes.
void check_grid_size(double width, double height, const MapOptions& options) {
  const double megapixels = width * height / 1.0e6;
  if (width >= 1.0 && height >= 1.0 && megapixels <= options.max_megapixels) return;
  std::ostringstream msg;
  msg.precision(4);
  msg << "geo: a map grid of " << width << " x " << height << " px (" << megapixels
      << " Mpx) is not usable: it must be at least 1 x 1 and at most map.max_megapixels = "
      << options.max_megapixels << " Mpx; check the rasters' georeference, choose a coarser px_per_m or a smaller area";
  throw Error(msg.str());
}

Bounds combined(Bounds a, const Bounds& b) {
  a.add({b.min_x, b.min_y});
  a.add({b.max_x, b.max_y});
  return a;
}

// The area's outline (south, west, north, east in degrees) in `to`.
Bounds area_in(const MapArea& area, const OGRSpatialReference& to) {
  const OGRSpatialReference lonlat = gdal::wgs84_lonlat();
  gdal::TransformPtr t = gdal::make_transform(lonlat, to);
  Bounds b;
  constexpr int kSamples = 16;
  for (int i = 0; i <= kSamples; ++i) {
    const double f = static_cast<double>(i) / kSamples;
    const double lon = area.west + f * (area.east - area.west), lat = area.south + f * (area.north - area.south);
    for (cv::Point2d p : {cv::Point2d(lon, area.south), cv::Point2d(lon, area.north), cv::Point2d(area.west, lat),
                          cv::Point2d(area.east, lat)}) {
      if (!t->Transform(1, &p.x, &p.y)) throw Error("geo: map.area cannot be projected");
      b.add(p);
    }
  }
  return b;
}

MapGrid plan_grid(const std::vector<SourceRaster>& inputs, const MapOptions& options) {
  const OGRSpatialReference lonlat = gdal::wgs84_lonlat();
  Bounds degrees;
  for (const auto& r : inputs) degrees = combined(degrees, bounds_in(r, lonlat));
  if (options.area) {
    const Bounds asked{options.area->west, options.area->east, options.area->south, options.area->north};
    degrees = degrees.clipped(asked);
    if (degrees.empty()) {
      throw Error("geo: the area " + map_area_text(*options.area) + " (S,W,N,E) does not overlap the map's rasters");
    }
  }
  MapGrid grid;
  grid.centre = {(degrees.min_y + degrees.max_y) / 2.0, (degrees.min_x + degrees.max_x) / 2.0};
  const OGRSpatialReference local = local_crs(grid);

  double finest = 0.0;
  Bounds metres;
  for (const auto& r : inputs) {
    finest = std::max(finest, 1.0 / input_metres_per_pixel(r, local));
    metres = combined(metres, bounds_in(r, local));
  }
  if (options.area) metres = metres.clipped(area_in(*options.area, local));
  grid.px_per_m = options.px_per_m > 0.0 ? options.px_per_m : finest;
  grid.origin_east = metres.min_x;
  grid.origin_north = metres.max_y;
  const double width = std::ceil((metres.max_x - metres.min_x) * grid.px_per_m);
  const double height = std::ceil((metres.max_y - metres.min_y) * grid.px_per_m);
  check_grid_size(width, height, options);
  grid.width = static_cast<int>(width);
  grid.height = static_cast<int>(height);
  return grid;
}

nlohmann::json made_by(const MapOptions& options) {
  nlohmann::json made = {{"by", "hopnav"}, {"px_per_m", options.px_per_m}, {"resampling_option", options.resampling}};
  if (options.area) made["area_swne"] = {options.area->south, options.area->west, options.area->north, options.area->east};
  if (options.nodata) made["nodata"] = *options.nodata;
  return made;
}

// Ingests into a temporary file, reads it back and removes it: the bounded
// path without a cache to keep (the map itself is then held in memory, 1-2
// bytes a pixel, as a map file memory-mapped is not).
Map ingest_to_temporary(const std::vector<SourceRaster>& inputs, const MapGrid& grid, const MapOptions& options,
                        const MapProgress& progress) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  std::string pattern = (dir / "hopnav-map-XXXXXX").string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) throw Error("geo: cannot make a temporary map file in " + dir.string());
  ::close(fd);
  const std::string path = pattern;
  struct Remove {
    std::string path;
    ~Remove() {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  } remove{path};
  IngestRequest r{&inputs, grid, &options, map_cache_key(options), made_by(options), path, progress};
  ingest_map_file(r);
  // Owned copies, not the file's mapping: a caller may keep the grey raster
  // beyond the Map (as with maps built in memory before), and the file goes.
  const Map mapped = load_map_file(path);
  Map map(mapped.grid(), mapped.grey().clone(), mapped.valid().clone(), mapped.sources());
  if (!mapped.colour().empty()) map.set_colour(mapped.colour().clone());
  std::vector<PyramidLevel> levels;
  for (const PyramidLevel& l : mapped.levels()) levels.push_back({l.halvings, l.grey.clone(), l.valid.clone()});
  map.set_levels(std::move(levels));
  return map;
}

// The map from options.cache_file when it was made from the same inputs and
// options (and, when `grid` is given, on that grid), else ingested.
Map ingested_map(const MapOptions& options, const MapGrid* grid, const MapProgress& progress) {
  if (!options.cache_file.empty()) {
    auto map = load_map_cache(options.cache_file, map_cache_key(options));
    if (map && (!grid || map->grid() == *grid)) return std::move(*map);  // a cache on another grid is stale here
  }
  const std::vector<SourceRaster> inputs = locate_sources(options);
  const MapGrid on = grid ? *grid : plan_grid(inputs, options);  // both checked against max_megapixels
  if (options.cache_file.empty()) return ingest_to_temporary(inputs, on, options, progress);
  IngestRequest r{&inputs, on, &options, map_cache_key(options), made_by(options), options.cache_file, progress};
  ingest_map_file(r);
  return load_map_file(options.cache_file);
}

}  // namespace

Map build_map(const MapOptions& options, const MapProgress& progress) {
  if (const std::string file = map_file_named(options); !file.empty()) return load_map_file(file);
  return ingested_map(options, nullptr, progress);
}

Map build_map_on_grid(const MapOptions& options, const MapGrid& grid, const MapProgress& progress) {
  check_grid_size(grid.width, grid.height, options);
  if (const std::string file = map_file_named(options); !file.empty()) {
    Map map = load_map_file(file);
    if (!(map.grid() == grid)) throw Error("geo: map file '" + file + "' is not on the grid asked");
    return map;
  }
  return ingested_map(options, &grid, progress);
}

bool ingest_map(const MapOptions& options, const std::string& path, const MapProgress& progress) {
  if (load_map_cache(path, map_cache_key(options))) return false;
  const std::vector<SourceRaster> inputs = locate_sources(options);
  IngestRequest r{&inputs, plan_grid(inputs, options), &options, map_cache_key(options), made_by(options), path, progress};
  ingest_map_file(r);
  return true;
}

MapGrid plan_map_grid(const MapOptions& options) { return plan_grid(locate_sources(options), options); }

double finest_input_px_per_m(const MapOptions& options, const MapGrid& grid) {
  const OGRSpatialReference local = local_crs(grid);
  double finest = 0.0;
  for (const auto& r : locate_sources(options)) finest = std::max(finest, 1.0 / input_metres_per_pixel(r, local));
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
