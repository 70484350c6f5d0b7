#include "hopnav/features/hog_tile_cache.hpp"

#include <algorithm>
#include <string>

#include "hopnav/core/error.hpp"
#include "hopnav/core/units.hpp"
#include "hopnav/features/descriptor_distance.hpp"

namespace hopnav {
namespace {
// A search square can straddle this many tiles at once.
constexpr size_t kTilesAtOnce = 4;
}  // namespace

HogTileCache::HogTileCache(const cv::Mat& grey_map, const HogOptions& hog,
                           const HogCacheOptions& options, cv::Rect area)
    : grey_(grey_map),
      hog_(hog),
      area_(validated_hog_area(grey_map, hog, area)),
      tile_px_(options.tile_px),
      budget_bytes_(static_cast<size_t>(options.budget_mib * kBytesPerMib)),
      prefetch_px_(options.prefetch_px) {
  if (tile_px_ < 1) throw Error("hog_cache: tile_px must be positive");
  const int positions_x = max_x() - min_x() + 1, positions_y = max_y() - min_y() + 1;
  // A map whose whole table fits in half the budget is one tile: tiling would
  // only add the overlap between tiles.
  if (tile_bytes(area_) <= budget_bytes_ / 2) tile_px_ = std::max(positions_x, positions_y);
  tiles_x_ = (positions_x + tile_px_ - 1) / tile_px_;
  tiles_y_ = (positions_y + tile_px_ - 1) / tile_px_;
  slots_.resize(static_cast<size_t>(tiles_x_) * static_cast<size_t>(tiles_y_));
  // The largest tile (the first) must fit as often as a search can need it.
  const size_t largest = tile_bytes(tile_area(0, 0));
  const size_t needed = std::min(kTilesAtOnce, slots_.size()) * largest;
  if (needed > budget_bytes_) {
    throw Error("hog_cache: budget_mib " + std::to_string(options.budget_mib) + " holds fewer than " +
                std::to_string(std::min(kTilesAtOnce, slots_.size())) + " tiles of tile_px " +
                std::to_string(tile_px_) + " (" + std::to_string(largest / kBytesPerMib) +
                " MiB each): raise the budget or lower tile_px");
  }
  // One tile is the whole table: build it now, as an untiled table was, so the
  // first frame does not pay for it (a node would drop frames meanwhile).
  if (slots_.size() == 1) table_for_window(min_x(), min_y());
}

cv::Rect HogTileCache::tile_area(int i, int j) const {
  const int x0 = min_x() + i * tile_px_, y0 = min_y() + j * tile_px_;
  const int x1 = std::min(x0 + tile_px_, max_x() + 1), y1 = std::min(y0 + tile_px_, max_y() + 1);
  // Window top-lefts x0..x1-1 need pixels x0 .. x1-1+window-1.
  return {x0, y0, x1 - x0 + hog_.window - 1, y1 - y0 + hog_.window - 1};
}

size_t HogTileCache::tile_bytes(cv::Rect area) const {
  const size_t blocks = static_cast<size_t>(area.width - hog_.block + 1) *
                        static_cast<size_t>(area.height - hog_.block + 1);
  return blocks * (static_cast<size_t>(hog_.block_histogram_size()) + 2) * sizeof(float);
}

size_t HogTileCache::resident_tiles() const {
  return static_cast<size_t>(std::count_if(slots_.begin(), slots_.end(),
                                           [](const Slot& s) { return s.table != nullptr; }));
}

void HogTileCache::make_room(size_t bytes) {
  while (resident_bytes_ + bytes > budget_bytes_) {
    Slot* oldest = nullptr;
    for (Slot& s : slots_) {
      if (s.table && (!oldest || s.last_used < oldest->last_used)) oldest = &s;
    }
    if (!oldest) return;
    resident_bytes_ -= oldest->table->memory_bytes();
    oldest->table.reset();
    ++tiles_evicted_;
  }
}

HogTileCache::~HogTileCache() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void HogTileCache::install(Slot& slot, TablePtr table) {
  make_room(table->memory_bytes());
  slot.table = std::move(table);
  resident_bytes_ += slot.table->memory_bytes();
  build_seconds_ += slot.table->build_seconds();
  ++tiles_built_;
}

std::shared_ptr<const HogLookupTable> HogTileCache::table_for_window(int x, int y) {
  if (!contains_window(x, y)) throw Error("hog: window outside the map");
  const int i = (x - min_x()) / tile_px_, j = (y - min_y()) / tile_px_;
  const size_t index = slot_index(i, j);
  Slot& slot = slots_[index];
  slot.last_used = ++clock_;
  if (slot.table) return slot.table;
  std::shared_future<TablePtr> prefetched;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = pending_.find(index); it != pending_.end()) {
      prefetched = it->second;
      pending_.erase(it);
      // Still queued: build it here instead of waiting for the thread.
      if (auto q = std::find(queue_.begin(), queue_.end(), index); q != queue_.end()) {
        queue_.erase(q);
        promises_.erase(index);
        prefetched = {};
      }
    }
  }
  if (prefetched.valid()) {
    if (prefetched.wait_for(std::chrono::seconds(0)) != std::future_status::ready) ++waits_;
    install(slot, prefetched.get());  // rethrows a failed build
    ++tiles_prefetched_;
  } else {
    install(slot, std::make_shared<const HogLookupTable>(grey_, hog_, tile_area(i, j)));
  }
  return slot.table;
}

void HogTileCache::harvest_prefetched() {
  // Finished builds join the resident tiles (and the budget) now, whether or
  // not the search ends up needing them, so nothing waits outside the budget.
  std::vector<std::pair<size_t, TablePtr>> ready;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (it->second.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
        try {
          ready.emplace_back(it->first, it->second.get());
        } catch (const std::exception&) {
          // A failed build is retried in the search's own thread when needed.
        }
        it = pending_.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (auto& [index, table] : ready) {
    Slot& slot = slots_[index];
    if (slot.table) continue;
    slot.last_used = ++clock_;
    install(slot, std::move(table));
    ++tiles_prefetched_;
  }
}

void HogTileCache::prefetch_near(int x, int y) {
  if (prefetch_px_ <= 0) return;
  harvest_prefetched();
  const int r = prefetch_px_;
  const int i0 = std::max(0, (x - r - min_x()) / tile_px_), i1 = std::min(tiles_x_ - 1, (x + r - min_x()) / tile_px_);
  const int j0 = std::max(0, (y - r - min_y()) / tile_px_), j1 = std::min(tiles_y_ - 1, (y + r - min_y()) / tile_px_);
  if (x + r < min_x() || y + r < min_y() || i1 < i0 || j1 < j0) return;
  bool queued = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const size_t index = slot_index(i, j);
        if (slots_[index].table || pending_.count(index)) continue;
        std::promise<TablePtr>& p = promises_[index];
        pending_[index] = p.get_future().share();
        queue_.push_back(index);
        queued = true;
      }
    }
    if (queued && !worker_.joinable()) worker_ = std::thread([this] { prefetch_loop(); });
  }
  if (queued) wake_.notify_one();
}

void HogTileCache::prefetch_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    const size_t index = queue_.front();
    queue_.pop_front();
    std::promise<TablePtr> promise = std::move(promises_.at(index));
    promises_.erase(index);
    const cv::Point tile = tile_of_slot(index);
    const cv::Rect area = tile_area(tile.x, tile.y);
    lock.unlock();
    try {
      promise.set_value(std::make_shared<const HogLookupTable>(grey_, hog_, area));
    } catch (...) {
      promise.set_exception(std::current_exception());
    }
    lock.lock();
  }
}

double HogTileCache::distance_at(int x, int y, const FrameDescriptor& frame) {
  return hog_distance_at(*table_for_window(x, y), x, y, frame);
}

}  // namespace hopnav
