#include "hopnav/features/hog_cache_options.hpp"

#include "hopnav/config/json_reader.hpp"

namespace hopnav {
namespace {
constexpr int kMinTile = 16;
constexpr int kMaxTile = 16384;
constexpr double kMaxBudgetMib = 1 << 20;
}  // namespace

void HogCacheOptions::read(JsonReader& in) {
  tile_px = in.integer("tile_px", tile_px, kMinTile, kMaxTile, "the HOG lookup table is built in tiles of this many window positions a side, on demand");
  budget_mib = in.number("budget_mib", budget_mib, 1.0, kMaxBudgetMib, "memory for HOG tiles; the least recently used are dropped beyond it");
  prefetch_px = in.integer("prefetch_px", prefetch_px, 0, kMaxTile, "tiles within this distance of a search are built ahead on a second thread; 0 = off");
}

nlohmann::json HogCacheOptions::to_json() const {
  return {{"tile_px", tile_px}, {"budget_mib", budget_mib}, {"prefetch_px", prefetch_px}};
}

}  // namespace hopnav
