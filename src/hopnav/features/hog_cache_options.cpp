#include "hopnav/features/hog_cache_options.hpp"

#include "hopnav/config/json_reader.hpp"

namespace hopnav {
namespace {
constexpr int kMinTile = 16;
constexpr int kMaxTile = 16384;
constexpr double kMaxBudgetMib = 1 << 20;
}  // namespace

void HogCacheOptions::read(JsonReader& in) {
  tile_px = in.integer("tile_px", tile_px, kMinTile, kMaxTile);
  budget_mib = in.number("budget_mib", budget_mib, 1.0, kMaxBudgetMib);
}

nlohmann::json HogCacheOptions::to_json() const {
  return {{"tile_px", tile_px}, {"budget_mib", budget_mib}};
}

}  // namespace hopnav
