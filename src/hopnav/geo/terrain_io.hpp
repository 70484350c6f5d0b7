#pragma once
// Terrain from and to rasters, through GDAL.
#include <memory>
#include <string>

#include "hopnav/geo/map_options.hpp"
#include "hopnav/geo/terrain.hpp"

namespace hopnav {


// A DEM raster (any GDAL format and CRS, one band of metres) resampled
// bilinearly onto `grid`. Raises hopnav::Error naming the file when it cannot
// be read, has no georeference, or does not reach the grid.
Terrain load_terrain(const std::string& file, const MapGrid& grid);

// Writes the heights as a one-band Float32 GeoTIFF in the grid's CRS, so any
// GDAL reader (and load_terrain) can take it.
void write_terrain_geotiff(const Terrain& terrain, const std::string& file);

// The grid a map's DEM is kept on: the map's area with a post every 2 m at most.
MapGrid map_terrain_grid(const MapGrid& map_grid);

// The map's ground heights, above map.dem_altitude_zero_m, on
// map_terrain_grid: map.dem resampled, or else the DEM its map file holds
// (hopnav-map ingest --dem; map.file, or a map file as the only raster);
// null when there is neither.
std::shared_ptr<const Terrain> load_map_terrain(const MapOptions& options, const MapGrid& map_grid);

}  // namespace hopnav
