// Large-map machinery on the demo data: the map cache, the mosaic generator,
// the pyramid global search's candidates and the HOG tile prefetch.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <unistd.h>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/features/descriptor_distance.hpp"
#include "hopnav/features/hog_tile_cache.hpp"
#include "hopnav/features/window_descriptor.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/geo/map_cache.hpp"
#include "hopnav/search/global_search.hpp"
#include "hopnav/sim/mosaic.hpp"
#include "support/demo_maps.hpp"

namespace fs = std::filesystem;

namespace {

// A scratch folder per test, removed afterwards.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("hopnav-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() { fs::remove_all(path_); }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

hopnav::MapOptions demo_options(const fs::path& raster, const fs::path& cache) {
  hopnav::MapOptions o;
  o.rasters = {raster.string()};
  o.px_per_m = 0.1;
  o.nodata = 0;
  o.cache_file = cache.string();
  return o;
}

fs::path demo_raster() { return fs::path(hopnav::source_dir()) / "data/demo/s2_ref_2016-06-08.tif"; }

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

}  // namespace

TEST(MapCache, TheSecondBuildLoadsTheFirstOnesPixels) {
  ScratchDir dir("cache");
  const hopnav::MapOptions o = demo_options(demo_raster(), dir / "demo.hopmap");
  const hopnav::Map built = hopnav::build_map(o);
  ASSERT_TRUE(fs::exists(dir / "demo.hopmap"));
  // The file is what the next build uses: it loads without building.
  const auto loaded = hopnav::load_map_cache(o.cache_file, hopnav::map_cache_key(o));
  ASSERT_TRUE(loaded.has_value());
  EXPECT_TRUE(loaded->grid() == built.grid());
  EXPECT_TRUE(same_pixels(loaded->grey(), built.grey()));
  EXPECT_TRUE(same_pixels(loaded->valid(), built.valid()));
  EXPECT_EQ(loaded->sources(), built.sources());
  const hopnav::Map again = hopnav::build_map(o);
  EXPECT_TRUE(same_pixels(again.grey(), built.grey()));
  EXPECT_NEAR(again.pixel_to_latlon({10, 20}).lat, built.pixel_to_latlon({10, 20}).lat, 1e-12);
}

TEST(MapCache, AChangedInputOrOptionMakesItStale) {
  ScratchDir dir("stale");
  fs::copy_file(demo_raster(), dir / "map.tif");
  hopnav::MapOptions o = demo_options(dir / "map.tif", dir / "map.hopmap");
  hopnav::build_map(o);
  ASSERT_TRUE(hopnav::load_map_cache(o.cache_file, hopnav::map_cache_key(o)).has_value());
  hopnav::MapOptions finer = o;
  finer.px_per_m = 0.05;
  EXPECT_FALSE(hopnav::load_map_cache(o.cache_file, hopnav::map_cache_key(finer)).has_value());
  fs::last_write_time(dir / "map.tif", fs::last_write_time(dir / "map.tif") + std::chrono::seconds(5));
  EXPECT_FALSE(hopnav::load_map_cache(o.cache_file, hopnav::map_cache_key(o)).has_value());
  // Building again rewrites it for the input as it is now.
  const hopnav::Map rebuilt = hopnav::build_map(o);
  EXPECT_TRUE(hopnav::load_map_cache(o.cache_file, hopnav::map_cache_key(o)).has_value());
  // A cache on another grid is not taken for the other date's map.
  hopnav::MapGrid other = rebuilt.grid();
  other.width -= 10;
  const hopnav::Map on_other = hopnav::build_map_on_grid(o, other);
  EXPECT_EQ(on_other.width(), other.width);
}

TEST(MapCache, ADamagedFileIsAnErrorNamingIt) {
  ScratchDir dir("damaged");
  const hopnav::MapOptions o = demo_options(demo_raster(), dir / "demo.hopmap");
  std::ofstream(dir / "demo.hopmap") << "not a map";
  try {
    hopnav::build_map(o);
    FAIL() << "no error";
  } catch (const hopnav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("demo.hopmap' is not a hopnav map file"), std::string::npos) << e.what();
  }
  fs::remove(dir / "demo.hopmap");
  hopnav::build_map(o);
  fs::resize_file(dir / "demo.hopmap", fs::file_size(dir / "demo.hopmap") - 100);
  EXPECT_THROW(hopnav::load_map_cache(o.cache_file, hopnav::map_cache_key(o)), hopnav::Error);
}

TEST(Mosaic, IsASquareOfRealPatchesOnTheRequestedGrid) {
  const hopnav::Map& a = hopnav::test::demo_map();
  const hopnav::Map& b = hopnav::test::demo_world();
  hopnav::MosaicSource s{"demo", a.grey(), b.grey(), a.valid() & b.valid()};
  hopnav::MosaicOptions o;
  o.megapixels = 1.0;
  o.px_per_m = 0.1;
  o.cell_px = 100;
  const hopnav::Mosaic m = hopnav::make_mosaic({s}, o);
  EXPECT_EQ(m.map.width(), 1000);
  EXPECT_EQ(m.map.height(), 1000);
  EXPECT_EQ(m.patches, 100);
  EXPECT_TRUE(m.world.grid() == m.map.grid());
  EXPECT_DOUBLE_EQ(m.map.px_per_m(), 0.1);
  EXPECT_NEAR(m.map.pixel_to_latlon({499.5, 499.5}).lat, o.centre.lat, 1e-9);
  // Every patch was cut from data: each has texture.
  for (int y = 0; y < 1000; y += 100) {
    for (int x = 0; x < 1000; x += 100) {
      cv::Scalar mean, sd;
      cv::meanStdDev(m.map.grey()(cv::Rect(x, y, 100, 100)), mean, sd);
      EXPECT_GT(sd[0], 2.0) << "patch at " << x << ", " << y;
    }
  }
  // The two dates differ (real second-date imagery), the same seed repeats.
  EXPECT_GT(cv::norm(m.map.grey(), m.world.grey(), cv::NORM_L1) / 1e6, 5.0);
  EXPECT_TRUE(same_pixels(hopnav::make_mosaic({s}, o).map.grey(), m.map.grey()));
  o.seed = 2;
  EXPECT_FALSE(same_pixels(hopnav::make_mosaic({s}, o).map.grey(), m.map.grey()));
  o.cell_px = 2000;
  EXPECT_THROW(hopnav::make_mosaic({s}, o), hopnav::Error);
}

TEST(GlobalSearchPyramid, MoreCandidatesFindMoreSecondDateFrames) {
  // Three halvings make the coarse frame 24 px, as on a 250 Mpx map: the
  // right place is often not the best coarse peak, but it is among the best few.
  const hopnav::Map& map = hopnav::test::demo_map();
  const hopnav::Map& world = hopnav::test::demo_world();
  auto hits = [&](int candidates) {
    hopnav::GlobalSearchOptions o;
    o.pyramid_levels = 3;
    o.candidates = candidates;
    hopnav::GlobalSearch g(map.grey(), map.valid(), o);
    int n = 0;
    for (int i = 0; i < 16; ++i) {
      const cv::Point tl(100 + 30 * i, 100 + 40 * (i % 8));
      const cv::Rect r(tl, cv::Size(192, 192));
      if (cv::countNonZero((map.valid() & world.valid())(r)) != r.area()) continue;
      const hopnav::GlobalResult res = g.locate(world.grey()(r).clone());
      n += res.found && cv::norm(res.top_left - cv::Point2d(tl)) <= 4.0;
    }
    return n;
  };
  // Measured: 9 of 16 with one candidate, 12 with 32 (two Sentinel-2 dates;
  // the 192 px frame, 1.9 km of ground, is 24 px at the coarse level). With
  // the blur's full-resolution sigma applied at the coarse level too (before
  // it was scaled to the level) they were 3 and 6.
  const int one = hits(1), many = hits(32);
  EXPECT_GT(many, one);
  EXPECT_GE(one, 7);
  EXPECT_GE(many, 10) << "with 1 candidate: " << one;
}

TEST(HogTileCache, PrefetchedTilesAreBuiltAheadWithTheSameValues) {
  const cv::Mat& grey = hopnav::test::demo_map().grey();
  hopnav::HogOptions hog = hopnav::HopConfig::from_preset("hopnav").hog;
  hopnav::HogCacheOptions o;
  o.tile_px = 128;
  o.budget_mib = 150;  // the whole table (90 MiB) exceeds half of it: tiled
  o.prefetch_px = 40;
  hopnav::HogTileCache ahead(grey, hog, o);
  o.prefetch_px = 0;
  hopnav::HogTileCache on_demand(grey, hog, o);
  const hopnav::FrameDescriptor frame(hopnav::compute_window_descriptor(hopnav::test::demo_world().grey(), {300, 300}, hog));
  ahead.prefetch_near(120, 120);  // near the corner of four tiles: all four are queued
  // Wait for the thread to finish them; they join on the next call. The
  // bound only keeps a broken prefetch from hanging the test: 30 s, since
  // under ThreadSanitizer the four builds took longer than 4 s.
  for (int i = 0; i < 1500 && ahead.tiles_prefetched() < 4; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ahead.prefetch_near(120, 120);
  }
  EXPECT_EQ(ahead.tiles_prefetched(), 4u);
  EXPECT_EQ(ahead.resident_tiles(), 4u);
  for (cv::Point p : {cv::Point(100, 100), cv::Point(130, 100), cv::Point(100, 130), cv::Point(140, 150)}) {
    EXPECT_EQ(ahead.distance_at(p.x, p.y, frame), on_demand.distance_at(p.x, p.y, frame));
  }
  EXPECT_EQ(ahead.tiles_built(), 4u);  // nothing built again in the search's thread
  EXPECT_EQ(on_demand.tiles_prefetched(), 0u);
}
