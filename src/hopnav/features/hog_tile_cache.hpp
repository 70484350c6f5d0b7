#pragma once
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <thread>
#include <vector>

#include "hopnav/features/hog_cache_options.hpp"
#include "hopnav/features/hog_lookup.hpp"

namespace hopnav {
struct FrameDescriptor;

// The map's HOG lookup (hog_lookup.hpp), tiled: tile (i, j) serves every
// window whose top-left lies in its tile_px square, so one table answers a
// whole window and the search reads it exactly as the untiled table. Tiles are
// built when first needed; beyond the budget the least recently used go.
// Values do not depend on the tiling (a tile's border gradients read the map
// pixels around it), nor on prefetching, which only moves a tile's build onto
// a second thread ahead of need. Used from one thread (the search's); the
// prefetch thread is its own.
class HogTileCache {
 public:
  // `area`: the part of the map windows may cover (default: all of it).
  HogTileCache(const cv::Mat& grey_map, const HogOptions& hog, const HogCacheOptions& options,
               cv::Rect area = cv::Rect());
  ~HogTileCache();  // stops the prefetch thread
  HogTileCache(const HogTileCache&) = delete;
  HogTileCache& operator=(const HogTileCache&) = delete;

  // Windows near top-left (x, y) are about to be searched: start building the
  // tiles within prefetch_px of it that are not resident (no-op when off).
  void prefetch_near(int x, int y);

  const HogOptions& options() const { return hog_; }
  int window() const { return hog_.window; }
  int min_x() const { return area_.x; }
  int min_y() const { return area_.y; }
  int max_x() const { return area_.x + area_.width - hog_.window; }
  int max_y() const { return area_.y + area_.height - hog_.window; }
  bool contains_window(int x, int y) const {
    return x >= min_x() && y >= min_y() && x <= max_x() && y <= max_y();
  }

  // The table holding the window with top-left (x, y); built if not resident.
  // The pointer stays valid while held, even if the tile is evicted meanwhile.
  std::shared_ptr<const HogLookupTable> table_for_window(int x, int y);
  // hog_distance_at on the right tile.
  double distance_at(int x, int y, const FrameDescriptor& frame);

  int tile_px() const { return tile_px_; }
  cv::Size tiles() const { return {tiles_x_, tiles_y_}; }
  size_t resident_tiles() const;
  size_t memory_bytes() const { return resident_bytes_; }  // resident tiles
  size_t budget_bytes() const { return budget_bytes_; }
  std::uint64_t tiles_built() const { return tiles_built_; }
  std::uint64_t tiles_evicted() const { return tiles_evicted_; }
  std::uint64_t tiles_prefetched() const { return tiles_prefetched_; }  // built on the second thread
  std::uint64_t waits() const { return waits_; }  // needed a tile whose prefetch had not finished
  double build_seconds() const { return build_seconds_; }  // all tiles built so far

 private:
  // Slots are row-major over tiles: (i, j) is column i, row j.
  size_t slot_index(int i, int j) const {
    return static_cast<size_t>(j) * static_cast<size_t>(tiles_x_) + static_cast<size_t>(i);
  }
  cv::Point tile_of_slot(size_t index) const {
    return {static_cast<int>(index % static_cast<size_t>(tiles_x_)), static_cast<int>(index / static_cast<size_t>(tiles_x_))};
  }
  struct Slot {
    std::shared_ptr<const HogLookupTable> table;
    std::uint64_t last_used = 0;
  };
  using TablePtr = std::shared_ptr<const HogLookupTable>;
  cv::Rect tile_area(int i, int j) const;
  size_t tile_bytes(cv::Rect area) const;
  void make_room(size_t bytes);
  void install(Slot& slot, TablePtr table);
  void harvest_prefetched();
  void prefetch_loop();

  const cv::Mat grey_;  // a header sharing the caller's pixels
  HogOptions hog_;
  cv::Rect area_;
  int tile_px_;
  int tiles_x_;
  int tiles_y_;
  size_t budget_bytes_;
  std::vector<Slot> slots_;
  std::uint64_t clock_ = 0;
  size_t resident_bytes_ = 0;
  std::uint64_t tiles_built_ = 0;
  std::uint64_t tiles_evicted_ = 0;
  double build_seconds_ = 0.0;
  std::uint64_t tiles_prefetched_ = 0;
  std::uint64_t waits_ = 0;

  // Prefetching: tile indices queued for the thread, and the builds it owes.
  int prefetch_px_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<size_t> queue_;
  std::map<size_t, std::shared_future<TablePtr>> pending_;
  std::map<size_t, std::promise<TablePtr>> promises_;
  bool stopping_ = false;
  std::thread worker_;  // started on the first prefetch
};

}  // namespace hopnav
