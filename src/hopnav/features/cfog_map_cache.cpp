#include "hopnav/features/cfog_map_cache.hpp"

#include <algorithm>
#include <optional>
#include <utility>

#include "hopnav/core/error.hpp"
#include "hopnav/core/thread_niceness.hpp"

namespace hopnav {

CfogMapCache::CfogMapCache(const cv::Mat& grey, const cv::Mat& valid, const CfogOptions& options,
                           std::size_t budget_bytes, int tile_px)
    : grey_(grey),
      valid_(valid),
      options_(options),
      budget_bytes_(budget_bytes),
      tile_px_(tile_px),
      tiles_x_((grey.cols + tile_px - 1) / std::max(1, tile_px)),
      tile_bytes_(static_cast<std::size_t>(cfog_planes(options)) * static_cast<std::size_t>(tile_px) *
                  static_cast<std::size_t>(tile_px) * sizeof(float)) {
  if (grey.type() != CV_8UC1) throw Error("cfog cache: the map must be 8-bit grey");
  if (!valid.empty() && (valid.size() != grey.size() || valid.type() != CV_8UC1)) {
    throw Error("cfog cache: the validity mask must be 8-bit and of the map's size");
  }
  if (tile_px < 1) throw Error("cfog cache: tiles need at least one pixel");
}

CfogMapCache::~CfogMapCache() { stop_maker(); }

void CfogMapCache::start_maker(int nice) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (maker_.joinable()) return;
  maker_stopping_ = false;
  maker_ = std::thread([this, nice] { run_maker(nice); });
}

void CfogMapCache::stop_maker() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!maker_.joinable()) return;
    maker_stopping_ = true;
  }
  queued_changed_.notify_all();
  maker_.join();
  const std::lock_guard<std::mutex> lock(mutex_);
  queue_.clear();
  queued_.clear();
}

void CfogMapCache::run_maker(int nice) {
  set_this_thread_niceness(nice);
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    queued_changed_.wait(lock, [&] { return maker_stopping_ || !queue_.empty(); });
    if (maker_stopping_) return;
    const cv::Point tile = queue_.front();
    queue_.pop_front();
    lock.unlock();
    make_and_keep(tile.x, tile.y);
    lock.lock();
    queued_.erase(key_of(tile.x, tile.y));
  }
}

void CfogMapCache::prefetch(cv::Rect area) {
  const cv::Rect inside = area & cv::Rect(0, 0, grey_.cols, grey_.rows);
  if (!inside.empty()) queue_missing_around(inside);
}

bool CfogMapCache::queue_missing_around(cv::Rect area) {
  // The ground a track flies onto next: half a tile around the area.
  const int around = tile_px_ / 2;
  const cv::Rect wider = (area + cv::Size(2 * around, 2 * around) - cv::Point(around, around)) &
                         cv::Rect(0, 0, grey_.cols, grey_.rows);
  bool queued = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!maker_.joinable() || maker_stopping_) return false;
    // The area's own tiles first: the next frame's square needs them most.
    for (const cv::Rect& part : {area, wider}) {
      for (const cv::Point& t : tiles_of(part)) {
        const std::uint64_t key = key_of(t.x, t.y);
        if (resident_.count(key) != 0 || queued_.count(key) != 0 || queue_.size() >= kMaxQueuedTiles) continue;
        queue_.push_back(t);
        queued_.insert(key);
        queued = true;
      }
    }
  }
  if (queued) queued_changed_.notify_all();
  return true;
}

cv::Rect CfogMapCache::tile_rect(int i, int j) const {
  return cv::Rect(i * tile_px_, j * tile_px_, tile_px_, tile_px_) & cv::Rect(0, 0, grey_.cols, grey_.rows);
}

CfogMapCache::Planes CfogMapCache::make_tile(int i, int j) const {
  Planes planes = cfog_cube_within(grey_, valid_, options_, tile_rect(i, j));
  for (cv::Mat& p : planes) p = p.clone();  // the tile's own pixels, not its border's
  return planes;
}

std::vector<cv::Point> CfogMapCache::tiles_of(cv::Rect area) const {
  std::vector<cv::Point> tiles;
  for (int j = area.y / tile_px_; j * tile_px_ < area.y + area.height; ++j) {
    for (int i = area.x / tile_px_; i * tile_px_ < area.x + area.width; ++i) tiles.emplace_back(i, j);
  }
  return tiles;
}

std::shared_ptr<const CfogMapCache::Planes> CfogMapCache::resident_tile(int i, int j) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = resident_.find(key_of(i, j));
  if (it == resident_.end()) return nullptr;
  recency_.splice(recency_.begin(), recency_, it->second.recency);
  return it->second.planes;
}

void CfogMapCache::make_and_keep(int i, int j) {
  // Made outside the lock: another thread's search need not wait for it (two
  // making the same tile at once make equal planes; the first kept wins).
  auto made = std::make_shared<const Planes>(make_tile(i, j));
  const std::uint64_t key = key_of(i, j);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (resident_.count(key) != 0) return;
  ++made_;
  while (!recency_.empty() && (resident_.size() + 1) * tile_bytes_ > budget_bytes_) {
    resident_.erase(recency_.back());
    recency_.pop_back();
    ++evicted_;
  }
  recency_.push_front(key);
  resident_[key] = Resident{std::move(made), recency_.begin()};
}

void CfogMapCache::start_frame() {
  const std::lock_guard<std::mutex> lock(mutex_);
  made_this_frame_ = false;
}

bool CfogMapCache::holds(cv::Rect area) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const cv::Point& t : tiles_of(area)) {
    if (resident_.count(key_of(t.x, t.y)) == 0) return false;
  }
  return true;
}

std::vector<cv::Mat> CfogMapCache::cube(cv::Rect area) {
  if ((area & cv::Rect(0, 0, grey_.cols, grey_.rows)) != area || area.empty()) {
    throw Error("cfog cache: the area asked for is not inside the map");
  }
  const std::vector<cv::Point> tiles = tiles_of(area);
  std::vector<std::shared_ptr<const Planes>> found;
  std::optional<cv::Point> missing;
  for (const cv::Point& t : tiles) {
    found.push_back(resident_tile(t.x, t.y));
    if (!found.back() && !missing) missing = t;
  }
  const bool maker_running = queue_missing_around(area);
  if (missing) {
    // The area's own cut-out (equal values), and without the maker one
    // missing tile for later.
    std::vector<cv::Mat> out = cfog_cube_within(grey_, valid_, options_, area);
    bool make = false;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++cubed_;
      make = !maker_running && !made_this_frame_;
      made_this_frame_ = made_this_frame_ || make;
    }
    if (make) make_and_keep(missing->x, missing->y);
    return out;
  }
  std::vector<cv::Mat> out(static_cast<std::size_t>(cfog_planes(options_)));
  for (cv::Mat& p : out) p.create(area.size(), CV_32F);
  for (std::size_t n = 0; n < tiles.size(); ++n) {
    const cv::Rect own = tile_rect(tiles[n].x, tiles[n].y);
    const cv::Rect part = own & area;
    for (std::size_t k = 0; k < out.size(); ++k) {
      (*found[n])[k](part - own.tl()).copyTo(out[k](part - area.tl()));
    }
  }
  return out;
}

std::size_t CfogMapCache::resident_bytes() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return resident_.size() * tile_bytes_;
}

std::uint64_t CfogMapCache::tiles_made() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return made_;
}

std::uint64_t CfogMapCache::areas_cubed() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return cubed_;
}

std::size_t CfogMapCache::tiles_queued() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size();
}

std::uint64_t CfogMapCache::tiles_evicted() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return evicted_;
}

}  // namespace hopnav
