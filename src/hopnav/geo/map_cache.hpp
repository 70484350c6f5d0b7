#pragma once
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hopnav/geo/map.hpp"
#include "hopnav/geo/terrain.hpp"
#include "hopnav/geo/map_options.hpp"

namespace hopnav {

// A map file (`.hopmap`, what `hopnav-map ingest` writes and `map.file` or
// `map.cache_file` name): a magic line, a JSON header (grid, sources, the key
// it was made for, how it was made) and the grey, validity and (optional)
// BGR rasters, page-aligned, so that loading is one mmap and the OS reads
// only the pages something looks at.
//
// The key names what the map was built from: the options that shape it and
// every input's path, size and modification time. A cache made from anything
// else is not used.
nlohmann::json map_cache_key(const MapOptions& options);

// Where each raster lies in a map file with a header of `header_bytes`:
// grey, validity, colour (optional), then `levels` halvings of the map for
// the global search (geo/map_pyramid.hpp), each its grey and validity.
struct MapFileLayout {
  struct Level {
    cv::Size size;
    size_t grey_at = 0, valid_at = 0;
  };
  size_t header_start = 0;  // the JSON header's first byte
  size_t grey_at = 0, valid_at = 0, colour_at = 0, total = 0;
  std::vector<Level> levels;  // levels[k - 1]: halved k times
  size_t terrain_at = 0;      // after the rest: a DEM's heights (float32, on the header's terrain grid) when it has one
  static MapFileLayout of(const MapGrid& grid, size_t header_bytes, bool colour, int levels = 0);
};

// The halvings a map file of this grid stores: the global search's coarse
// level with its default options, and every level above it.
int map_file_levels(const MapGrid& grid);

// The file's leading bytes for a header of exactly `header` (magic + length).
std::string map_file_preamble(const std::string& header);

// True when `path` is a readable file starting as a map file does.
bool is_map_file(const std::string& path);

// The map file the options name: map.file, or a map file as the only
// raster; empty when they name none.
std::string map_file_named(const MapOptions& options);

// The JSON header of a map file (for `hopnav-map info`); raises hopnav::Error
// naming the file when it is not a map file or is damaged or cut short.
nlohmann::json read_map_file_header(const std::string& path);

// The map in `path`, whatever it was made from. Raises hopnav::Error naming
// the file when it is absent, not a map file, damaged or cut short.
Map load_map_file(const std::string& path);

// The DEM a map file holds (hopnav-map ingest --dem), in the DEM's own
// metres on its terrain grid; nothing when it holds none. Raises
// hopnav::Error naming the file when it is not a map file, damaged or cut short.
std::optional<Terrain> load_map_file_terrain(const std::string& path);

// The map in `path` if the file exists and was made for `key`; nothing when
// it is absent or stale. A file that exists but is not a map cache (or is cut
// short) raises hopnav::Error naming it.
std::optional<Map> load_map_cache(const std::string& path, const nlohmann::json& key);

// Writes a map held in memory, atomically (a temporary file renamed into place).
void write_map_cache(const Map& map, const std::string& path, const nlohmann::json& key);

// The JSON of a grid, as map files hold it.
nlohmann::json map_grid_to_json(const MapGrid& grid);

}  // namespace hopnav
