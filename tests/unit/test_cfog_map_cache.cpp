// The map's CFOG cube kept in tiles (features/cfog_map_cache.hpp): what it
// hands a search equals the cube the search made of its own square, at the
// map's edges, next to invalid pixels and after tiles were evicted; and a
// flight localised with it gives the estimates it gave without.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "hopnav/eval/evaluator.hpp"
#include "hopnav/features/cfog.hpp"
#include "hopnav/features/cfog_map_cache.hpp"
#include "support/demo_dataset.hpp"
#include "support/demo_maps.hpp"

namespace {

// The largest difference between the cache's cube over `area` and the
// cube of the cut-out around it (area plus the cube's reach, inside the map),
// as the matcher made it before the cache.
double worst_difference(hopnav::CfogMapCache& cache, const cv::Mat& grey, const cv::Mat& valid,
                        const hopnav::CfogOptions& o, cv::Rect area) {
  const int reach = hopnav::cfog_reach_px(o);
  const cv::Rect around =
      (area + cv::Size(2 * reach, 2 * reach) - cv::Point(reach, reach)) & cv::Rect(0, 0, grey.cols, grey.rows);
  const std::vector<cv::Mat> own = hopnav::cfog_cube(grey(around), o, valid(around));
  const std::vector<cv::Mat> cached = cache.cube(area);
  EXPECT_EQ(cached.size(), own.size());
  double worst = 0.0;
  for (size_t k = 0; k < own.size(); ++k) {
    EXPECT_EQ(cached[k].size(), area.size());
    worst = std::max(worst, cv::norm(cached[k], own[k](area - around.tl()), cv::NORM_INF));
  }
  return worst;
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
    EXPECT_EQ(worst_difference(cache, m.grey, m.valid, o, area), 0.0) << area;
  }
  // The hole and its neighbours are zero in every plane, as without the cache.
  const std::vector<cv::Mat> around_hole = cache.cube(cv::Rect(220, 230, 80, 60));
  for (const cv::Mat& p : around_hole) EXPECT_EQ(cv::countNonZero(p(cv::Rect(8, 8, 62, 42))), 0);
  EXPECT_GT(cache.tiles_made(), 4u);
  EXPECT_EQ(cache.tiles_evicted(), 0u);
}

TEST(CfogMapCache, StaysWithinItsBudgetAndGivesTheSameCubeAfterEvicting) {
  const MapWithAHole m = map_with_a_hole();
  const hopnav::CfogOptions o;
  const size_t tile_bytes = static_cast<size_t>(o.orientations) * 128 * 128 * sizeof(float);
  hopnav::CfogMapCache cache(m.grey, m.valid, o, 6 * tile_bytes, 128);
  // A track across the map and back: more tiles than the budget holds.
  for (int x = 20; x + 200 < m.grey.cols; x += 37) {
    EXPECT_EQ(worst_difference(cache, m.grey, m.valid, o, cv::Rect(x, 300 + x / 4, 180, 180)), 0.0) << x;
    EXPECT_LE(cache.resident_bytes(), cache.budget_bytes());
  }
  const std::uint64_t made = cache.tiles_made();
  EXPECT_GT(cache.tiles_evicted(), 0u);
  EXPECT_EQ(worst_difference(cache, m.grey, m.valid, o, cv::Rect(30, 305, 180, 180)), 0.0);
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
