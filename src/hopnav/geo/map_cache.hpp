#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "hopnav/geo/map.hpp"
#include "hopnav/geo/map_options.hpp"

namespace hopnav {

// A built map kept on disk: a small JSON header (grid, sources, and the key
// it was made for) and the grey and validity rasters, page-aligned, so that
// loading is one mmap and the OS reads only the pages something looks at.
//
// The key names what the map was built from: the options that shape it and
// every input's path, size and modification time. A cache made from anything
// else is not used.
nlohmann::json map_cache_key(const MapOptions& options);

// The map in `path` if the file exists and was made for `key`; nothing when
// it is absent or stale. A file that exists but is not a map cache (or is cut
// short) raises hopnav::Error naming it.
std::optional<Map> load_map_cache(const std::string& path, const nlohmann::json& key);

// Writes atomically (a temporary file renamed into place).
void write_map_cache(const Map& map, const std::string& path, const nlohmann::json& key);

}  // namespace hopnav
