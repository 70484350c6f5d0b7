#pragma once
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>

#include "hopnav/geo/map.hpp"

namespace hopnav {

// XYZ tiles (Web Mercator, EPSG:3857, 256 px, the slippy-map convention)
// rendered from the reference map: colour if the map has it, else grey;
// transparent where the map has no data. PNG-encoded tiles are cached (LRU).
// Thread-safe.
class TileRenderer {
 public:
  static constexpr int kTileSize = 256;

  explicit TileRenderer(const Map& map, size_t cache_tiles = 1024);

  // Zooms worth asking for: from the whole map in about one tile to two
  // levels past the map's own resolution.
  int min_zoom() const { return min_zoom_; }
  int max_zoom() const { return max_zoom_; }
  int native_zoom() const { return native_zoom_; }

  // True when (z, x, y) is a tile of the XYZ scheme at a zoom we serve.
  bool valid(int z, int x, int y) const;
  // The PNG of a valid tile, or empty when it does not touch the map.
  std::optional<std::string> png(int z, int x, int y);

  // Tile column/row holding a point at zoom z (for clients and tests).
  static std::pair<int, int> tile_of(const LatLon& p, int z);
  // The lat/lon of a pixel position (may be fractional) within a tile.
  static LatLon latlon_of(int z, int x, int y, double px, double py);

 private:
  std::string render(int z, int x, int y) const;

  const Map& map_;
  double south_, west_, north_, east_;  // the map's bounds
  int min_zoom_ = 0, max_zoom_ = 0, native_zoom_ = 0;
  size_t capacity_;
  std::mutex mutex_;
  using Key = std::tuple<int, int, int>;
  std::list<std::pair<Key, std::string>> lru_;  // most recent first
  std::map<Key, std::list<std::pair<Key, std::string>>::iterator> index_;
};

}  // namespace hopnav
