#pragma once
// Private to geo/: streams source rasters onto a map grid, strip by strip,
// into a map file (geo/map_cache.hpp), never holding the whole grid or a
// whole-map temporary in memory.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopnav/geo/map.hpp"
#include "hopnav/geo/map_options.hpp"
#include "hopnav/geo/source_raster.hpp"

namespace hopnav {

// `step` names what runs ("resampling", "stretching to 8 bits"), `done` its share in [0, 1].
using IngestProgress = std::function<void(const std::string& step, double done)>;

struct IngestRequest {
  const std::vector<SourceRaster>* inputs = nullptr;  // the first listed wins where they overlap
  MapGrid grid;
  const MapOptions* options = nullptr;
  nlohmann::json key;         // what the map file is made from (map_cache_key)
  nlohmann::json made;        // how it was made, kept in the header (tool, area, ...)
  std::string path;           // written atomically: a temporary file renamed into place
  IngestProgress progress;    // may be empty
};

// Writes the map file. Inputs with more than 8 bits are stretched from their
// 0.5-99.5 % percentiles (over every valid pixel, exactly) to 0..255 as one;
// 8-bit inputs are kept as they are. Raises hopnav::Error naming the file on
// a bad input, or when no input covers the grid.
void ingest_map_file(const IngestRequest& request);

}  // namespace hopnav
