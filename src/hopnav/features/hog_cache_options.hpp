#pragma once
#include <nlohmann/json.hpp>

namespace hopnav {
class JsonReader;

// How much of the map's HOG lookup is resident. The table costs ~150 B per map
// pixel, so a 250 Mpx map's whole table (~37 GB) cannot be held: it is built in
// square tiles of window positions on demand and the least recently used tiles
// are dropped beyond a budget. A map whose whole table fits in half the
// budget (up to ~2.6 Mpx by default) is one tile: the whole table, as untiled.
struct HogCacheOptions {
  // Side of a tile, in window top-left positions. Each tile tabulates
  // (tile_px + window - 1)^2 block positions (neighbours overlap by a window),
  // so larger tiles waste less on overlap but take longer to build. Measured
  // (hopnav HOG layout): 256 px 0.07 s / 25 MiB, 512 px 0.35 s / 65 MiB,
  // 1024 px 1.1 s / 203 MiB.
  int tile_px = 512;
  // Resident tiles at most (MiB), plus the one a prefetch is building. Must
  // hold 4 tiles: a search square can straddle four of them. 768 MiB keeps a
  // 250 Mpx map's node under 2 GiB (README "Large maps").
  double budget_mib = 768.0;
  // When a search comes this close (px) to a tile it does not hold yet, that
  // tile is built on a second thread, so crossing into it does not stall the
  // frame (0: off; tiles are then built when first needed). Values do not
  // depend on it: only when a tile is built.
  int prefetch_px = 160;

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
