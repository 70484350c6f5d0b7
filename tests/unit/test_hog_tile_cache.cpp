#include <gtest/gtest.h>

#include <random>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/eval/crop_trials.hpp"
#include "hopnav/features/descriptor_distance.hpp"
#include "hopnav/features/hog_tile_cache.hpp"
#include "hopnav/features/window_descriptor.hpp"
#include "hopnav/search/registrar.hpp"
#include "support/demo_maps.hpp"

namespace {

using hopnav::HogCacheOptions;
using hopnav::HogTileCache;

hopnav::HogOptions hopnav_hog() { return hopnav::HopConfig::from_preset("hopnav").hog; }

HogCacheOptions tiles_of(int tile_px, double budget_mib) {
  HogCacheOptions o;
  o.tile_px = tile_px;
  o.budget_mib = budget_mib;
  return o;
}

hopnav::FrameDescriptor second_date_window(cv::Point tl, const hopnav::HogOptions& hog) {
  return hopnav::FrameDescriptor(hopnav::compute_window_descriptor(hopnav::test::demo_world().grey(), tl, hog));
}

}  // namespace

TEST(HogTileCache, TiledDistancesEqualTheWholeTable) {
  const cv::Mat& grey = hopnav::test::demo_map().grey();
  const hopnav::HogOptions hog = hopnav_hog();
  const hopnav::HogLookupTable whole(grey, hog);
  HogTileCache tiled(grey, hog, tiles_of(100, 150));  // the whole table (90 MiB) exceeds half the budget
  ASSERT_GT(tiled.tiles().area(), 4);
  const hopnav::FrameDescriptor frame = second_date_window({300, 300}, hog);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> x(whole.min_x(), whole.max_x()), y(whole.min_y(), whole.max_y());
  for (int i = 0; i < 300; ++i) {
    // Every third point on a tile seam, where a neighbour tile takes over.
    const int px = i % 3 == 0 ? 100 * (1 + i % 4) - (i % 2) : x(rng), py = y(rng);
    EXPECT_EQ(tiled.distance_at(px, py, frame), hopnav::hog_distance_at(whole, px, py, frame))
        << "at " << px << ", " << py;
  }
  EXPECT_EQ(tiled.max_x(), whole.max_x());
  EXPECT_EQ(tiled.max_y(), whole.max_y());
}

TEST(HogTileCache, ResidentTilesStayWithinTheBudget) {
  const cv::Mat& grey = hopnav::test::demo_map().grey();
  const hopnav::HogOptions hog = hopnav_hog();
  const HogCacheOptions o = tiles_of(64, 60);  // a 64-px tile: (64 + 191 - 31)^2 blocks, ~7.3 MiB
  HogTileCache tiled(grey, hog, o);
  const hopnav::FrameDescriptor frame = second_date_window({200, 200}, hog);
  const double first_pass = tiled.distance_at(tiled.min_x(), tiled.min_y(), frame);
  // Sweep the whole map, row by row, one window per tile: each tile is needed once.
  for (int y = tiled.min_y(); y <= tiled.max_y(); y += 64) {
    for (int x = tiled.min_x(); x <= tiled.max_x(); x += 64) {
      tiled.distance_at(x, y, frame);
      ASSERT_LE(tiled.memory_bytes(), tiled.budget_bytes());
    }
  }
  EXPECT_EQ(tiled.tiles_built(), static_cast<std::uint64_t>(tiled.tiles().area()));
  EXPECT_GT(tiled.tiles_evicted(), 0u);
  EXPECT_LT(tiled.resident_tiles(), static_cast<size_t>(tiled.tiles().area()));
  // The first tile was evicted long ago: it is rebuilt, with the same values.
  EXPECT_EQ(tiled.distance_at(tiled.min_x(), tiled.min_y(), frame), first_pass);
  EXPECT_EQ(tiled.tiles_built(), static_cast<std::uint64_t>(tiled.tiles().area()) + 1);
}

TEST(HogTileCache, RecentlyUsedTilesAreKept) {
  const cv::Mat& grey = hopnav::test::demo_map().grey();
  const hopnav::HogOptions hog = hopnav_hog();
  HogTileCache tiled(grey, hog, tiles_of(64, 40));  // room for 5 tiles
  const hopnav::FrameDescriptor frame = second_date_window({200, 200}, hog);
  tiled.distance_at(0, 0, frame);  // tile (0, 0)
  for (int i = 1; i <= 8; ++i) {
    tiled.distance_at(64 * i, 64, frame);  // a new tile each time...
    tiled.distance_at(0, 0, frame);        // ...while (0, 0) stays in use
  }
  EXPECT_EQ(tiled.tiles_built(), 9u);  // (0, 0) was never rebuilt
}

TEST(HogTileCache, ABudgetBelowFourTilesIsAnError) {
  const cv::Mat& grey = hopnav::test::demo_map().grey();
  try {
    HogTileCache tiled(grey, hopnav_hog(), tiles_of(256, 20));
    FAIL() << "no error";
  } catch (const hopnav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("hog_cache: budget_mib"), std::string::npos) << e.what();
  }
}

TEST(HogTileCache, ParticleSearchOnSmallTilesRegistersAsOnOneTile) {
  hopnav::HopConfig one = hopnav::HopConfig::from_preset("hopnav");
  one.hog_cache = tiles_of(4096, 1024);  // the whole demo map in one tile
  hopnav::HopConfig small = one;
  small.hog_cache = tiles_of(96, 150);
  hopnav::Registrar a(hopnav::test::demo_map(), one), b(hopnav::test::demo_map(), small);
  ASSERT_EQ(a.table().tiles().area(), 1);
  ASSERT_GT(b.table().tiles().area(), 9);
  hopnav::CropTrialOptions o;
  o.count = 40;
  o.max_shift_px = 15.0;
  const auto ta = hopnav::run_crop_trials(hopnav::test::demo_map(), hopnav::test::demo_world(), a, o, false);
  const auto tb = hopnav::run_crop_trials(hopnav::test::demo_map(), hopnav::test::demo_world(), b, o, false);
  ASSERT_EQ(ta.size(), tb.size());
  for (size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].result.centre, tb[i].result.centre) << "trial " << i;
    EXPECT_EQ(ta[i].result.fixed, tb[i].result.fixed) << "trial " << i;
  }
  EXPECT_GT(b.table().tiles_built(), 1u);
}

TEST(HogTileCache, ConfigKeysAreReadAndChecked) {
  const auto c = hopnav::HopConfig::from_json({{"hog_cache", {{"tile_px", 512}, {"budget_mib", 300}}}}, ".");
  EXPECT_EQ(c.hog_cache.tile_px, 512);
  EXPECT_EQ(c.hog_cache.budget_mib, 300);
  EXPECT_EQ(c.to_json()["hog_cache"]["tile_px"], 512);
  EXPECT_THROW(hopnav::HopConfig::from_json({{"hog_cache", {{"tile_px", 0}}}}, "."), hopnav::Error);
  EXPECT_THROW(hopnav::HopConfig::from_json({{"hog_cache", {{"tiles", 4}}}}, "."), hopnav::Error);
}
