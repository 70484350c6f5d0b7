#include "hopnav/geo/terrain_io.hpp"

#include <limits>

#include "hopnav/core/error.hpp"
#include "hopnav/geo/gdal_handles.hpp"
#include "hopnav/geo/map_cache.hpp"
#include "hopnav/geo/source_raster.hpp"
#include "hopnav/geo/strip_warper.hpp"

namespace hopnav {
namespace {
// map.dem is kept with a post every 2 m: finer than the public DEMs (25-30 m)
// and than the footprint means it is read for; a lidar DSM keeps its shape.
constexpr double kTerrainPxPerM = 0.5;
}  // namespace

Terrain load_terrain(const std::string& file, const MapGrid& grid) {
  gdal::register_drivers_once();
  MapOptions options;
  options.rasters = {file};
  options.px_per_m = grid.px_per_m;
  const std::vector<SourceRaster> sources = locate_sources(options);  // names the file when it cannot
  const OGRSpatialReference local = local_crs(grid);
  GDALDatasetUniquePtr src = gdal::open_raster(file);
  Warped w = warp_onto(sources.front(), src.get(), grid, local, options, "bilinear");
  if (cv::countNonZero(w.valid) == 0) throw Error("terrain: '" + file + "' does not reach the map's area");
  w.grey.setTo(std::numeric_limits<float>::quiet_NaN(), w.valid == 0);
  return Terrain(grid, w.grey);
}

void write_terrain_geotiff(const Terrain& terrain, const std::string& file) {
  gdal::register_drivers_once();
  gdal::QuietErrors quiet;
  GDALDriver* gtiff = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (gtiff == nullptr) throw Error("geo: GDAL has no GTiff driver");
  const MapGrid& g = terrain.grid();
  const char* creation[] = {"COMPRESS=DEFLATE", "PREDICTOR=3", nullptr};
  GDALDatasetUniquePtr out(gtiff->Create(file.c_str(), g.width, g.height, 1, GDT_Float32, const_cast<char**>(creation)));
  if (!out) throw Error("geo: cannot create '" + file + "': " + gdal::QuietErrors::last_message());
  double gt[6] = {g.origin_east, 1.0 / g.px_per_m, 0.0, g.origin_north, 0.0, -1.0 / g.px_per_m};
  out->SetGeoTransform(gt);
  const OGRSpatialReference local = local_crs(g);
  out->SetSpatialRef(&local);
  const cv::Mat& h = terrain.heights();
  if (out->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, g.width, g.height, h.data, g.width, g.height, GDT_Float32, 0,
                                      static_cast<GSpacing>(h.step)) != CE_None) {
    throw Error("geo: writing '" + file + "' failed: " + gdal::QuietErrors::last_message());
  }
  out.reset();
}

MapGrid map_terrain_grid(const MapGrid& map_grid) { return terrain_grid(map_grid, kTerrainPxPerM); }

std::shared_ptr<const Terrain> load_map_terrain(const MapOptions& options, const MapGrid& map_grid) {
  if (!options.dem.empty()) {
    return std::make_shared<const Terrain>(
        load_terrain(options.dem, map_terrain_grid(map_grid)).raised(-options.dem_altitude_zero_m));
  }
  const std::string map_file = map_file_named(options);
  if (map_file.empty()) return nullptr;
  std::optional<Terrain> held = load_map_file_terrain(map_file);
  if (!held) return nullptr;
  return std::make_shared<const Terrain>(held->raised(-options.dem_altitude_zero_m));
}

}  // namespace hopnav
