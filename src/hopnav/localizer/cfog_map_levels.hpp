#pragma once
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "hopnav/features/cfog.hpp"
#include "hopnav/features/cfog_map_cache.hpp"
#include "hopnav/features/hog_options.hpp"

namespace hopnav {
class Map;

// The map at each level the CFOG matcher matches windows on (cfog_halvings:
// the map itself and its halvings), each level with its cube kept in tiles
// between searches (CfogMapCache) when the options give it memory. One per
// localiser, shared by its local, height and global searches' matchers; made
// whole when constructed (a halving of a large map is no work for a frame).
class CfogMapLevels {
 public:
  struct Level {
    cv::Mat grey, valid;
    std::unique_ptr<CfogMapCache> cubes;  // null: each square cubed anew
  };
  // `halvings`: the levels wanted besides the map's own (0). The map's own
  // pyramid levels (map files keep them for the global search) are used where
  // they are the level wanted. `with_cubes`: a tile cache per level, each of
  // options.map_cache_mb (none when that is 0).
  CfogMapLevels(const Map& map, const CfogOptions& options, const std::vector<int>& halvings, bool with_cubes);
  CfogMapLevels(const CfogMapLevels&) = delete;
  CfogMapLevels& operator=(const CfogMapLevels&) = delete;

  // The levels the layouts' windows are matched on (cfog_halvings of each),
  // with their tile caches.
  static std::shared_ptr<CfogMapLevels> for_layouts(const Map& map, const CfogOptions& options,
                                                    const std::vector<HogOptions>& layouts);

  // The same levels' images (shared, not copied) without tile caches: for the
  // global search's verifications, scattered over the map, which would only
  // evict the track's tiles.
  std::shared_ptr<CfogMapLevels> without_cubes() const;

  bool has(int halvings) const { return levels_.count(halvings) != 0; }
  // Throws when the level was not made.
  const Level& level(int halvings) const;

  // The tile caches' makers and frames (CfogMapCache), on every level.
  void start_maker(int nice);
  void stop_maker();
  void start_frame();
  // `area`: map pixels of the map's own level; each level makes its share.
  void prefetch(cv::Rect area);

 private:
  CfogMapLevels() = default;
  std::map<int, Level> levels_;
};

}  // namespace hopnav
