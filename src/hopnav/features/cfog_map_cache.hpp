#pragma once
#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <unordered_map>
#include <vector>

#include "hopnav/features/cfog.hpp"

namespace hopnav {

// The map's CFOG cube (features/cfog.hpp), kept in square tiles as the local
// searches ask for it: a flight searches squares that overlap from one frame
// to the next, and the map side's cube was a fifth of a local match's time
// (a 192-px window: 0.8 of 4.1 ms) spent again on pixels cubed the frame
// before. A tile is cubed from its square and the border the cube's value
// depends on (cfog_reach_px), so every value equals the cube of any cut-out
// that holds that border — the one a search made for itself before. Tiles
// are made when first asked for; beyond the budget the least recently used
// go. Safe from several threads (one lock; a tile is made outside it).
class CfogMapCache {
 public:
  // `grey`, `valid`: the map's (8-bit; valid may be empty). They must outlive
  // the cache.
  CfogMapCache(const cv::Mat& grey, const cv::Mat& valid, const CfogOptions& options, std::size_t budget_bytes,
               int tile_px = kDefaultTilePx);

  // The cube over `area` (which must lie inside the map): orientations planes
  // of area's size, equal to the planes cfog_cube gives for a cut-out of the
  // map holding `area` and cfog_reach_px around it.
  std::vector<cv::Mat> cube(cv::Rect area);

  int tile_px() const { return tile_px_; }
  std::size_t budget_bytes() const { return budget_bytes_; }
  std::size_t resident_bytes() const;
  std::uint64_t tiles_made() const;
  std::uint64_t tiles_evicted() const;

  static constexpr int kDefaultTilePx = 256;

 private:
  using Planes = std::vector<cv::Mat>;
  struct Resident {
    std::shared_ptr<const Planes> planes;
    std::list<std::uint64_t>::iterator recency;  // position in recency_ (front: latest)
  };
  std::shared_ptr<const Planes> tile(int i, int j);
  Planes make_tile(int i, int j) const;
  std::uint64_t key_of(int i, int j) const {
    return static_cast<std::uint64_t>(j) * static_cast<std::uint64_t>(tiles_x_) + static_cast<std::uint64_t>(i);
  }
  cv::Rect tile_rect(int i, int j) const;

  const cv::Mat grey_, valid_;
  const CfogOptions options_;
  const std::size_t budget_bytes_;
  const int tile_px_;
  const int tiles_x_;
  const std::size_t tile_bytes_;

  mutable std::mutex mutex_;
  std::unordered_map<std::uint64_t, Resident> resident_;
  std::list<std::uint64_t> recency_;
  std::uint64_t made_ = 0, evicted_ = 0;
};

}  // namespace hopnav
