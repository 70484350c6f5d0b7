#pragma once
#include <functional>
#include <string>
#include <vector>

#include "hopnav/geo/map.hpp"
#include "hopnav/geo/map_options.hpp"

namespace hopnav {

// `step` names what runs, `done` its share in [0, 1] (for a progress bar).
using MapProgress = std::function<void(const std::string& step, double done)>;

// The map options name: the map file `options.file` as it is, else
// `options.rasters` mosaicked onto one local metric grid that covers them
// all (see MapGrid; clipped to `options.area` when set) and converted to
// 8-bit grey, streamed window by window into a map file
// (geo/map_cache.hpp): `options.cache_file` when set (reused when made from
// the same inputs and options), else a temporary one, memory-mapped and
// removed at once. Where inputs overlap the first one listed wins. Raises
// hopnav::Error naming the file on any bad input.
Map build_map(const MapOptions& options, const MapProgress& progress = nullptr);

// The same, onto a given grid: used to cut "other date" imagery exactly on the
// grid of a reference map. Pixels no input covers are marked invalid.
Map build_map_on_grid(const MapOptions& options, const MapGrid& grid, const MapProgress& progress = nullptr);

// Writes the map file of options.rasters to `path` (the bounded path above)
// unless `path` already holds one made from the same inputs and options.
// True when it was written, false when reused.
bool ingest_map(const MapOptions& options, const std::string& path, const MapProgress& progress = nullptr);

// The grid build_map would make for these options (no pixels read).
MapGrid plan_map_grid(const MapOptions& options);

// The finest resolution among the inputs, in px per metre of `grid`'s projection.
double finest_input_px_per_m(const MapOptions& options, const MapGrid& grid);

// The same projection, origin and extent at another resolution.
MapGrid rescaled_grid(const MapGrid& grid, double px_per_m);

}  // namespace hopnav
