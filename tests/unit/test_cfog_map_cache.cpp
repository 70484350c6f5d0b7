// The map's CFOG cube kept in tiles (features/cfog_map_cache.hpp): what it
// hands a search equals the cube the search made of its own square, at the
// map's edges, next to invalid pixels and after tiles were evicted; and a
// flight localised with it gives the estimates it gave without.
#include <gtest/gtest.h>

#include <chrono>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "hopnav/eval/evaluator.hpp"
#include "hopnav/features/cfog.hpp"
#include "hopnav/features/cfog_map_cache.hpp"
#include "support/demo_dataset.hpp"
#include "support/demo_maps.hpp"

namespace {

// The largest difference between a cube and the cube of the cut-out around
// `area` (area plus the cube's reach, inside the map), as the matcher made
// it before the cache.
double worst_difference(const std::vector<cv::Mat>& cube, const cv::Mat& grey, const cv::Mat& valid,
                        const hopnav::CfogOptions& o, cv::Rect area) {
  const int reach = hopnav::cfog_reach_px(o);
  const cv::Rect around =
      (area + cv::Size(2 * reach, 2 * reach) - cv::Point(reach, reach)) & cv::Rect(0, 0, grey.cols, grey.rows);
  const std::vector<cv::Mat> own = hopnav::cfog_cube(grey(around), o, valid(around));
  EXPECT_EQ(cube.size(), own.size());
  double worst = 0.0;
  for (size_t k = 0; k < own.size(); ++k) {
    EXPECT_EQ(cube[k].size(), area.size());
    worst = std::max(worst, cv::norm(cube[k], own[k](area - around.tl()), cv::NORM_INF));
  }
  return worst;
}

// The cache's cube over `area` once every tile it touches is resident (each
// frame's first call while one is missing cubes the area itself and makes one tile).
std::vector<cv::Mat> from_tiles(hopnav::CfogMapCache& cache, cv::Rect area) {
  for (int frames = 0; !cache.holds(area) && frames < 16; ++frames) {
    cache.start_frame();
    cache.cube(area);
  }
  EXPECT_TRUE(cache.holds(area)) << area;
  return cache.cube(area);
}

struct MapWithAHole {
  cv::Mat grey, valid;
};

// The demo map with a block of pixels no input covers, across tile borders.
MapWithAHole map_with_a_hole() {
  MapWithAHole m{hopnav::test::demo_map().grey().clone(), hopnav::test::demo_map().valid().clone()};
  m.valid(cv::Rect(230, 240, 60, 40)).setTo(0);
  return m;
}

}  // namespace

TEST(CfogMapCache, CubeEqualsTheCubeOfTheSquaresOwnCutOut) {
  const MapWithAHole m = map_with_a_hole();
  const hopnav::CfogOptions o;
  hopnav::CfogMapCache cache(m.grey, m.valid, o, 64u << 20, 128);
  const int reach = hopnav::cfog_reach_px(o);
  // Inside one tile, across four (and the hole), and where the square's own
  // border reached the map's edges, as the matcher's squares do there.
  for (const cv::Rect area : {cv::Rect(10 + reach, 20, 100, 90), cv::Rect(200, 200, 232, 232),
                              cv::Rect(reach, reach, 150, 150),
                              cv::Rect(m.grey.cols - 140 - reach, m.grey.rows - 120 - reach, 140, 120)}) {
    const bool held = cache.holds(area);
    // Asked for first: the area's own cut-out (unless its tiles were made for an earlier one).
    EXPECT_EQ(worst_difference(cache.cube(area), m.grey, m.valid, o, area), 0.0) << area;
    // Then from the tiles alone.
    EXPECT_EQ(worst_difference(from_tiles(cache, area), m.grey, m.valid, o, area), 0.0) << area << held;
  }
  // The hole and its neighbours are zero in every plane, as without the cache.
  const std::vector<cv::Mat> around_hole = from_tiles(cache, cv::Rect(220, 230, 80, 60));
  for (const cv::Mat& p : around_hole) EXPECT_EQ(cv::countNonZero(p(cv::Rect(8, 8, 62, 42))), 0);
  EXPECT_GT(cache.tiles_made(), 4u);
  EXPECT_GT(cache.areas_cubed(), 0u);
  EXPECT_EQ(cache.tiles_evicted(), 0u);
}

// A search far from the track (a global answer's confirmation) costs one
// tile more than cubing its square, not every tile the square touches; a
// track that stays there is served from the tiles a few frames later.
TEST(CfogMapCache, AnAreaAskedForOnceMakesOneTile) {
  const hopnav::Map& map = hopnav::test::demo_map();
  hopnav::CfogMapCache cache(map.grey(), map.valid(), hopnav::CfogOptions{}, 64u << 20, 128);
  const cv::Rect square(200, 200, 232, 232);  // across 3 x 3 tiles of 128 px, moved 8 px too
  // One frame's searches there: one tile, however many of them (turns tried).
  for (int turn = 0; turn < 5; ++turn) cache.cube(square);
  EXPECT_EQ(cache.tiles_made(), 1u);
  EXPECT_EQ(cache.areas_cubed(), 5u);
  int frames = 1;
  while (!cache.holds(square + cv::Point(frames, 0))) {
    cache.start_frame();
    cache.cube(square + cv::Point(frames, 0));  // a track moving a pixel a frame
    ++frames;
  }
  EXPECT_EQ(cache.tiles_made(), 9u);
  EXPECT_EQ(frames, 9);
  const std::uint64_t cubed = cache.areas_cubed();
  cache.start_frame();
  cache.cube(square + cv::Point(frames, 0));
  EXPECT_EQ(cache.areas_cubed(), cubed);  // served from the tiles
}

// Beside the tracking the tiles are the maker thread's: the frame that finds
// them missing makes none itself, and soon after its square's tiles and the
// ground around them are resident, with the values its cut-out had.
TEST(CfogMapCache, BesideTheTrackingTheMakerThreadMakesTheTilesAroundTheSquare) {
  const hopnav::Map& map = hopnav::test::demo_map();
  const hopnav::CfogOptions o;
  hopnav::CfogMapCache cache(map.grey(), map.valid(), o, 64u << 20, 128);
  cache.start_maker(0);
  const cv::Rect square(150, 150, 232, 232);  // x, y 150-381: 2 x 2 tiles of 128 px
  const std::vector<cv::Mat> cold = cache.cube(square);
  EXPECT_EQ(cache.areas_cubed(), 1u);
  EXPECT_LT(worst_difference(cold, map.grey(), map.valid(), o, square), 1e-6);
  // With half a tile around it (86-445): 4 x 4 tiles.
  constexpr std::uint64_t kAround = 16;
  for (int waited_ms = 0; cache.tiles_made() < kAround && waited_ms < 10000; waited_ms += 10) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(cache.tiles_made(), kAround);
  EXPECT_EQ(cache.tiles_queued(), 0u);
  // The next frames' squares, 60 px on, are served from tiles made by then.
  const cv::Rect moved = square + cv::Point(60, 60);
  EXPECT_TRUE(cache.holds(moved));
  const std::vector<cv::Mat> warm = cache.cube(moved);
  EXPECT_EQ(cache.areas_cubed(), 1u);
  EXPECT_LT(worst_difference(warm, map.grey(), map.valid(), o, moved), 1e-6);
  cache.stop_maker();
  // Stopped: a miss makes one tile a frame on the caller's thread again.
  const cv::Rect far(500, 500, 232, 232);  // the map is 760 px square
  cache.start_frame();
  cache.cube(far);
  EXPECT_EQ(cache.tiles_made(), kAround + 1);
}

// A global answer's ground, asked for before any search goes there: the
// maker makes its tiles, so the search that confirms the answer cubes no
// cut-out of its own; without the maker nothing is made.
TEST(CfogMapCache, APrefetchedAreaIsMadeBeforeAnySearchAsksForIt) {
  const hopnav::Map& map = hopnav::test::demo_map();
  const hopnav::CfogOptions o;
  const cv::Rect square(400, 300, 232, 232);
  hopnav::CfogMapCache without(map.grey(), map.valid(), o, 64u << 20, 128);
  without.prefetch(square);
  EXPECT_EQ(without.tiles_made(), 0u);
  EXPECT_FALSE(without.holds(square));

  hopnav::CfogMapCache cache(map.grey(), map.valid(), o, 64u << 20, 128);
  cache.start_maker(19);
  // Whether the maker has made every tile of `area` within 10 s.
  const auto held_soon = [&cache](cv::Rect area) {
    for (int waited_ms = 0; !cache.holds(area) && waited_ms < 10000; waited_ms += 10) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return cache.holds(area);
  };
  cache.prefetch(square);
  ASSERT_TRUE(held_soon(square));
  const std::vector<cv::Mat> warm = cache.cube(square);
  EXPECT_EQ(cache.areas_cubed(), 0u) << "no search cubed a cut-out of its own";
  EXPECT_LT(worst_difference(warm, map.grey(), map.valid(), o, square), 1e-6);
  // An area reaching past the map's edge asks for the part inside it.
  cache.prefetch(cv::Rect(-100, -100, 232, 232));
  EXPECT_TRUE(held_soon(cv::Rect(0, 0, 132, 132)));
  cache.stop_maker();
}

TEST(CfogMapCache, StaysWithinItsBudgetAndGivesTheSameCubeAfterEvicting) {
  const MapWithAHole m = map_with_a_hole();
  const hopnav::CfogOptions o;
  const size_t tile_bytes = static_cast<size_t>(hopnav::cfog_planes(o)) * 128 * 128 * sizeof(float);
  hopnav::CfogMapCache cache(m.grey, m.valid, o, 12 * tile_bytes, 128);  // a square touches up to 9
  // A track across the map and back: more tiles than the budget holds.
  for (int x = 20; x + 200 < m.grey.cols; x += 37) {
    const cv::Rect area(x, 300 + x / 4, 180, 180);
    EXPECT_EQ(worst_difference(from_tiles(cache, area), m.grey, m.valid, o, area), 0.0) << x;
    EXPECT_LE(cache.resident_bytes(), cache.budget_bytes());
  }
  const std::uint64_t made = cache.tiles_made();
  EXPECT_GT(cache.tiles_evicted(), 0u);
  const cv::Rect start(30, 305, 180, 180);
  EXPECT_FALSE(cache.holds(start));
  EXPECT_EQ(worst_difference(from_tiles(cache, start), m.grey, m.valid, o, start), 0.0);
  EXPECT_GT(cache.tiles_made(), made);  // the start's tiles had gone and were made again
}

TEST(CfogMapCache, RefusesAnAreaOutsideTheMap) {
  const hopnav::Map& map = hopnav::test::demo_map();
  hopnav::CfogMapCache cache(map.grey(), map.valid(), hopnav::CfogOptions{}, 16u << 20);
  EXPECT_THROW(cache.cube(cv::Rect(-1, 0, 50, 50)), std::exception);
  EXPECT_THROW(cache.cube(cv::Rect(map.width() - 10, 0, 50, 50)), std::exception);
}

// The localiser's searches near the track read the cached cube: the demo
// flight's estimates are those of searches that cube their own squares.
TEST(CfogMapCache, TheDemoFlightLocalisesAsWithoutTheCache) {
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  const hopnav::Map map = hopnav::dataset_map(d);
  hopnav::HopConfig cached = hopnav::HopConfig::from_preset("hopnav");
  ASSERT_EQ(cached.localizer.matcher, "cfog");
  ASSERT_GT(cached.localizer.cfog.map_cache_mb, 0.0);
  hopnav::HopConfig uncached = cached;
  uncached.localizer.cfog.map_cache_mb = 0.0;
  const auto a = hopnav::run_method("hop", d, map, cached, nullptr);
  const auto b = hopnav::run_method("hop", d, map, uncached, nullptr);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  int registered = 0;
  for (size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_EQ(a.frames[k].estimate.map_px, b.frames[k].estimate.map_px) << k;
    EXPECT_EQ(a.frames[k].estimate.md, b.frames[k].estimate.md) << k;
    EXPECT_EQ(a.frames[k].estimate.state, b.frames[k].estimate.state) << k;
    registered += a.frames[k].estimate.state == hopnav::TrackState::registered;
  }
  EXPECT_GT(registered, 60);  // the flight registers: the comparison is of real matches
}
