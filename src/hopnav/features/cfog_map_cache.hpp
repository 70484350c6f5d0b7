#pragma once
#include <cstddef>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <list>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "hopnav/features/cfog.hpp"

namespace hopnav {

// The map's CFOG cube (features/cfog.hpp), kept in square tiles as the local
// searches ask for it: a flight searches squares that overlap from one frame
// to the next, and the map side's cube was a fifth of a local match's time
// (a 192-px window: 0.8 of 4.1 ms) spent again on pixels cubed the frame
// before. A tile is cubed from its square and the border the cube's value
// depends on (cfog_reach_px), so every value equals the cube of any cut-out
// that holds that border — the one a search made for itself before. An area
// whose tiles are not all resident is cubed as its own cut-out, as before,
// and one of its missing tiles is made, one a frame at most (start_frame): a
// frame's searches on ground no search has seen (a global answer's
// confirmation tries several turns there) cost one tile more than before,
// not every tile the square touches for each search (four 256-px tiles:
// 4.7 ms against the square's 0.9 cold on this machine; a latency
// benchmark's answer frames took 52-72 ms instead of 25-28), and a track
// entering new ground has its tiles a few frames later. Beyond the budget
// the least recently used tiles go. Safe from several threads (one lock;
// cubes are made outside it).
//
// Beside the tracking (start_maker), the missing tiles are made on the
// cache's own thread instead, with those of the ground around the area
// asked for (where the next frames' squares go), so that no frame pays for
// a tile: in the latency benchmark the frames after a first fix searched in
// 6.5-7 ms against 2.5-3.5 while the track's tiles were made one a frame.
// What cube() gives is the same either way (a tile's values are its
// cut-out's).
class CfogMapCache {
 public:
  // `grey`, `valid`: the map's (8-bit; valid may be empty). They must outlive
  // the cache.
  CfogMapCache(const cv::Mat& grey, const cv::Mat& valid, const CfogOptions& options, std::size_t budget_bytes,
               int tile_px = kDefaultTilePx);
  ~CfogMapCache();
  CfogMapCache(const CfogMapCache&) = delete;
  CfogMapCache& operator=(const CfogMapCache&) = delete;

  // The tile maker's thread, at this niceness (Linux, as the search
  // workers'); stop_maker lets the tile it is making finish. Without it
  // (deterministic mode) a miss makes one tile a frame on the caller's thread.
  void start_maker(int nice);
  void stop_maker();

  // The cube over `area` (which must lie inside the map): cfog_planes()
  // planes of area's size, equal to the planes cfog_cube gives for a cut-out of the
  // map holding `area` and cfog_reach_px around it.
  std::vector<cv::Mat> cube(cv::Rect area);
  // Asks the maker for the missing tiles of `area` (clipped to the map) and
  // the ground around it, before any search asks for them there: a global
  // search's answer is confirmed on ground no track has flown. Nothing
  // without the maker (deterministic mode), where cube() is the same anyway.
  void prefetch(cv::Rect area);
  // A new frame: the next miss may make a tile again.
  void start_frame();
  // Every tile `area` touches is resident: cube(area) copies from them.
  bool holds(cv::Rect area) const;

  int tile_px() const { return tile_px_; }
  std::size_t budget_bytes() const { return budget_bytes_; }
  std::size_t resident_bytes() const;
  std::uint64_t tiles_made() const;
  std::uint64_t tiles_evicted() const;
  std::uint64_t areas_cubed() const;  // asked for while some tile was missing
  std::size_t tiles_queued() const;   // waiting for the maker

  // A 232-px square touches up to nine; smaller tiles waste less on a track's
  // first frames on new ground (a tile is made whole for the part a square needs).
  static constexpr int kDefaultTilePx = 128;
  // The maker's queue holds at most this many tiles (a 232-px square and the
  // ground around it touch up to 16); beyond, a miss asks again later.
  static constexpr std::size_t kMaxQueuedTiles = 32;

 private:
  using Planes = std::vector<cv::Mat>;
  struct Resident {
    std::shared_ptr<const Planes> planes;
    std::list<std::uint64_t>::iterator recency;  // position in recency_ (front: latest)
  };
  // The resident tile (i, j), or null; a hit counts as its latest use.
  std::shared_ptr<const Planes> resident_tile(int i, int j);
  void make_and_keep(int i, int j);
  Planes make_tile(int i, int j) const;
  // The tiles `area` touches, as (i, j).
  std::vector<cv::Point> tiles_of(cv::Rect area) const;
  std::uint64_t key_of(int i, int j) const {
    return static_cast<std::uint64_t>(j) * static_cast<std::uint64_t>(tiles_x_) + static_cast<std::uint64_t>(i);
  }
  cv::Rect tile_rect(int i, int j) const;
  // Queues the missing tiles `area` and the ground around it touch, if the
  // maker runs; whether it does.
  bool queue_missing_around(cv::Rect area);
  void run_maker(int nice);

  const cv::Mat grey_, valid_;
  const CfogOptions options_;
  const std::size_t budget_bytes_;
  const int tile_px_;
  const int tiles_x_;
  const std::size_t tile_bytes_;

  mutable std::mutex mutex_;
  std::unordered_map<std::uint64_t, Resident> resident_;
  std::list<std::uint64_t> recency_;
  std::uint64_t made_ = 0, evicted_ = 0, cubed_ = 0;
  bool made_this_frame_ = false;

  // The maker: tiles to make, first asked first made, and the thread.
  std::condition_variable queued_changed_;
  std::deque<cv::Point> queue_;
  std::unordered_set<std::uint64_t> queued_;
  bool maker_stopping_ = false;
  std::thread maker_;
};

}  // namespace hopnav
