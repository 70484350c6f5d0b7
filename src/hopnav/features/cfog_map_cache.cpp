#include "hopnav/features/cfog_map_cache.hpp"

#include <algorithm>

#include "hopnav/core/error.hpp"

namespace hopnav {

CfogMapCache::CfogMapCache(const cv::Mat& grey, const cv::Mat& valid, const CfogOptions& options,
                           std::size_t budget_bytes, int tile_px)
    : grey_(grey),
      valid_(valid),
      options_(options),
      budget_bytes_(budget_bytes),
      tile_px_(tile_px),
      tiles_x_((grey.cols + tile_px - 1) / std::max(1, tile_px)),
      tile_bytes_(static_cast<std::size_t>(options.orientations) * static_cast<std::size_t>(tile_px) *
                  static_cast<std::size_t>(tile_px) * sizeof(float)) {
  if (grey.type() != CV_8UC1) throw Error("cfog cache: the map must be 8-bit grey");
  if (!valid.empty() && (valid.size() != grey.size() || valid.type() != CV_8UC1)) {
    throw Error("cfog cache: the validity mask must be 8-bit and of the map's size");
  }
  if (tile_px < 1) throw Error("cfog cache: tiles need at least one pixel");
}

cv::Rect CfogMapCache::tile_rect(int i, int j) const {
  return cv::Rect(i * tile_px_, j * tile_px_, tile_px_, tile_px_) & cv::Rect(0, 0, grey_.cols, grey_.rows);
}

CfogMapCache::Planes CfogMapCache::make_tile(int i, int j) const {
  const cv::Rect own = tile_rect(i, j);
  const int reach = cfog_reach_px(options_);
  const cv::Rect around = (own + cv::Size(2 * reach, 2 * reach) - cv::Point(reach, reach)) &
                          cv::Rect(0, 0, grey_.cols, grey_.rows);
  Planes cube = cfog_cube(grey_(around), options_, valid_.empty() ? cv::Mat() : valid_(around));
  Planes planes;
  planes.reserve(cube.size());
  for (const cv::Mat& p : cube) planes.push_back(p(own - around.tl()).clone());
  return planes;
}

std::shared_ptr<const CfogMapCache::Planes> CfogMapCache::tile(int i, int j) {
  const std::uint64_t key = key_of(i, j);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = resident_.find(key); it != resident_.end()) {
      recency_.splice(recency_.begin(), recency_, it->second.recency);
      return it->second.planes;
    }
  }
  // Made outside the lock: another thread's search need not wait for it (two
  // making the same tile at once make equal planes; the first kept wins).
  auto made = std::make_shared<const Planes>(make_tile(i, j));
  const std::lock_guard<std::mutex> lock(mutex_);
  if (const auto it = resident_.find(key); it != resident_.end()) return it->second.planes;
  ++made_;
  while (!recency_.empty() && (resident_.size() + 1) * tile_bytes_ > budget_bytes_) {
    resident_.erase(recency_.back());
    recency_.pop_back();
    ++evicted_;
  }
  recency_.push_front(key);
  resident_[key] = Resident{made, recency_.begin()};
  return made;
}

std::vector<cv::Mat> CfogMapCache::cube(cv::Rect area) {
  if ((area & cv::Rect(0, 0, grey_.cols, grey_.rows)) != area || area.empty()) {
    throw Error("cfog cache: the area asked for is not inside the map");
  }
  std::vector<cv::Mat> out(static_cast<std::size_t>(options_.orientations));
  for (cv::Mat& p : out) p.create(area.size(), CV_32F);
  for (int j = area.y / tile_px_; j * tile_px_ < area.y + area.height; ++j) {
    for (int i = area.x / tile_px_; i * tile_px_ < area.x + area.width; ++i) {
      const std::shared_ptr<const Planes> planes = tile(i, j);
      const cv::Rect own = tile_rect(i, j);
      const cv::Rect part = own & area;
      for (std::size_t k = 0; k < out.size(); ++k) {
        (*planes)[k](part - own.tl()).copyTo(out[k](part - area.tl()));
      }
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

std::uint64_t CfogMapCache::tiles_evicted() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return evicted_;
}

}  // namespace hopnav
