#pragma once
#include <nlohmann/json.hpp>

namespace hopnav {
class JsonReader;

// How much of the map's HOG lookup is resident. The table costs ~150 B per map
// pixel, so a 250 Mpx map's whole table (~37 GB) cannot be held: it is built in
// square tiles of window positions on demand and the least recently used tiles
// are dropped beyond a budget. A map smaller than one tile is one tile: the
// whole table, exactly as before tiling.
struct HogCacheOptions {
  // Side of a tile, in window top-left positions. Each tile tabulates
  // (tile_px + window - 1)^2 block positions (neighbours overlap by a window),
  // so larger tiles waste less on overlap but stall longer when built.
  int tile_px = 1024;
  // Resident tiles at most (MiB). Must hold 4 tiles: a search square can
  // straddle four of them.
  double budget_mib = 1024.0;

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
