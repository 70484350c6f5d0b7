// Streamed map ingestion (hopnav-map ingest, build_map): tile folders land
// where their zoom and numbers say, a large mosaic ingests under a memory
// limit no whole-map buffer fits in, re-ingesting reuses the file, and every
// bad input is refused with a message naming it.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/geo/map_cache.hpp"
#include "hopnav/geo/strip_remapper.hpp"
#include "hopnav/geo/strip_warper.hpp"
#include "hopnav/geo/terrain_io.hpp"
#include "hopnav/search/map_pyramid.hpp"
#include "support/command_run.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A fresh directory per test, removed after it.
class MapIngest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hopnav-ingest-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string at(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

// XYZ numbering's tile corner (x, y at zoom z, pixel (px, py) of `tile` px) in degrees.
hopnav::LatLon tile_pixel_latlon(int z, int x, int y, double px, double py, int tile) {
  const double n = std::ldexp(1.0, z);
  const double fx = (x + px / tile) / n, fy = (y + py / tile) / n;
  return {std::atan(std::sinh(kPi * (1.0 - 2.0 * fy))) * 180.0 / kPi, fx * 360.0 - 180.0};
}

// 2 x 2 tiles of 256 px at zoom 16 (~2.4 m/px at the equator... here near
// Turku, ~1.2 m/px): dark, with one bright 3 x 3 px spot in tile (x0 + 1, y0)
// at pixel (100, 60).
constexpr int kZoom = 16, kX0 = 37000, kY0 = 18700, kTile = 256;
void write_tiles(const fs::path& root, bool tms, int odd_tile_px = 0) {
  for (int dx = 0; dx < 2; ++dx) {
    for (int dy = 0; dy < 2; ++dy) {
      const int side = (odd_tile_px > 0 && dx == 1 && dy == 1) ? odd_tile_px : kTile;
      cv::Mat tile(side, side, CV_8UC3, cv::Scalar(30, 30, 30));
      // Texture so that nothing is flat, and the spot.
      cv::randu(tile, cv::Scalar::all(20), cv::Scalar::all(40));
      if (dx == 1 && dy == 0) cv::rectangle(tile, cv::Rect(99, 59, 3, 3), cv::Scalar::all(250), cv::FILLED);
      const int y = kY0 + dy;
      const int file_y = tms ? (1 << kZoom) - 1 - y : y;
      const fs::path folder = root / std::to_string(kZoom) / std::to_string(kX0 + dx);
      fs::create_directories(folder);
      cv::imwrite((folder / (std::to_string(file_y) + ".png")).string(), tile);
    }
  }
  if (tms) {
    std::ofstream(root / "tilemapresource.xml") << "<TileMap><SRS>EPSG:3857</SRS></TileMap>\n";
  }
}

hopnav::MapOptions options_for(const std::string& source, double px_per_m) {
  hopnav::MapOptions o;
  o.rasters = {source};
  o.px_per_m = px_per_m;
  return o;
}

void expect_spot_at_its_tile_place(const hopnav::Map& map) {
  // The spot's centroid (it is a few map pixels across).
  const cv::Moments m = cv::moments(map.grey() > 120, true);
  ASSERT_GT(m.m00, 0.0);
  const cv::Point2d at(m.m10 / m.m00, m.m01 / m.m00);
  const hopnav::LatLon truth = tile_pixel_latlon(kZoom, kX0 + 1, kY0, 100.5, 60.5, kTile);
  const cv::Point2d expected = map.latlon_to_pixel(truth);
  // Within a pixel of the grid (1 px/m; a tile pixel is 1.17 m here).
  EXPECT_NEAR(at.x, expected.x, 1.0);
  EXPECT_NEAR(at.y, expected.y, 1.0);
}

TEST_F(MapIngest, XyzTileFolderLandsWhereItsZoomAndNumbersSay) {
  write_tiles(dir_ / "xyz", false);
  const hopnav::Map map = hopnav::build_map(options_for(at("xyz"), 1.0));
  // 512 x 512 tile px of ~1.18 m on the ground at this latitude.
  EXPECT_NEAR(map.width(), 2 * kTile * 2.387 * std::cos(tile_pixel_latlon(kZoom, kX0, kY0 + 1, 0, 0, kTile).lat * kPi / 180.0), 4.0);
  expect_spot_at_its_tile_place(map);
}

TEST_F(MapIngest, TmsTileFolderIsReadWithItsRowsFromTheSouth) {
  write_tiles(dir_ / "tms", true);
  expect_spot_at_its_tile_place(hopnav::build_map(options_for(at("tms"), 1.0)));
}

TEST_F(MapIngest, MissingTilesAreNoData) {
  write_tiles(dir_ / "xyz", false);
  fs::remove(dir_ / "xyz" / std::to_string(kZoom) / std::to_string(kX0) / (std::to_string(kY0 + 1) + ".png"));
  const hopnav::Map map = hopnav::build_map(options_for(at("xyz"), 1.0));
  const double coverage = cv::countNonZero(map.valid()) / static_cast<double>(map.grey().total());
  EXPECT_NEAR(coverage, 0.75, 0.02);
  EXPECT_EQ(map.valid().at<uchar>(map.height() - 5, 5), 0);  // the south-west tile is gone
  EXPECT_EQ(map.valid().at<uchar>(5, 5), 255);
}

TEST_F(MapIngest, WebTilesAreRemappedAsGdalsWarperResamplesThem) {
  // Web-Mercator tiles (one missing) onto the map's transverse Mercator:
  // the remap path's result against GDAL's warper, bilinear both.
  write_tiles(dir_ / "xyz", false);
  fs::remove(dir_ / "xyz" / std::to_string(kZoom) / std::to_string(kX0) / (std::to_string(kY0 + 1) + ".png"));
  const hopnav::MapOptions o = options_for(at("xyz"), 1.0);
  const hopnav::MapGrid grid = hopnav::plan_map_grid(o);
  const std::vector<hopnav::SourceRaster> sources = hopnav::locate_sources(o);
  ASSERT_EQ(sources.size(), 1U);
  const hopnav::SourceRaster& r = sources.front();
  GDALDatasetUniquePtr src = hopnav::gdal::open_raster(r.info.dataset);
  ASSERT_TRUE(src);
  const OGRSpatialReference local = hopnav::local_crs(grid);
  const double finer_by = (1.0 / grid.px_per_m) / hopnav::input_metres_per_pixel(r, local);
  ASSERT_TRUE(hopnav::can_remap(r, src.get(), o, "bilinear", finer_by));
  // GDAL's warper keeps what remap cannot do alike: another kernel, no-data values, much finer sources.
  EXPECT_FALSE(hopnav::can_remap(r, src.get(), o, "average", finer_by));
  hopnav::MapOptions with_nodata = o;
  with_nodata.nodata = 0.0;
  EXPECT_FALSE(hopnav::can_remap(r, src.get(), with_nodata, "bilinear", finer_by));
  EXPECT_FALSE(hopnav::can_remap(r, src.get(), o, "bilinear", 3.0));
  // Nor other projections: the demo's UTM scene stays with GDAL's warper.
  const hopnav::MapOptions utm = options_for(hopnav::test::demo_map_raster(), 0.1);
  const hopnav::SourceRaster scene = hopnav::locate_sources(utm).front();
  GDALDatasetUniquePtr scene_src = hopnav::gdal::open_raster(scene.info.dataset);
  ASSERT_TRUE(scene_src);
  EXPECT_FALSE(hopnav::is_web_mercator(scene.crs));
  EXPECT_FALSE(hopnav::can_remap(scene, scene_src.get(), utm, "bilinear", 1.0));

  const hopnav::Warped remapped = hopnav::remap_onto(r, src.get(), grid, local, o);
  const hopnav::Warped warped = hopnav::warp_onto(r, src.get(), grid, local, o, "bilinear");
  // Both see the same ground, but for a ring of a pixel where a pixel's
  // neighbours fall off the tiles (GDAL reweights them, remap repeats the edge).
  cv::Mat disagree;
  cv::bitwise_xor(remapped.valid, warped.valid, disagree);
  const double perimeter = 2.0 * (grid.width + grid.height) * 1.5;  // the outline and the missing tile's edges
  EXPECT_LT(cv::countNonZero(disagree), 2.0 * perimeter);
  const double coverage = cv::countNonZero(remapped.valid) / static_cast<double>(grid.width * grid.height);
  EXPECT_NEAR(coverage, 0.75, 0.02);
  cv::Mat both = remapped.valid & warped.valid, inner;
  cv::erode(both, inner, cv::Mat::ones(5, 5, CV_8U));
  cv::Mat difference;
  cv::absdiff(remapped.grey, warped.grey, difference);
  double worst = 0.0;
  cv::minMaxLoc(difference, nullptr, &worst, nullptr, nullptr, inner);
  // remap resolves a place to 1/32 px: at most that share of the steepest
  // step (the spot's 220 levels), on the tiles' noise (20) far less.
  EXPECT_LT(worst, 220.0 / 32.0) << "grey levels";
  EXPECT_LT(cv::mean(difference, inner)[0], 0.1) << "grey levels";
  std::printf("remap vs warp: %d of %d px valid in one only, grey |difference| mean %.3f, worst %.2f\n",
              cv::countNonZero(disagree), grid.width * grid.height, cv::mean(difference, inner)[0], worst);
  // The map file says which resampled it.
  ASSERT_TRUE(hopnav::ingest_map(o, at("m.hopmap")));
  EXPECT_EQ(hopnav::read_map_file_header(at("m.hopmap")).at("made").at("resampled_by"), nlohmann::json({"remap"}));
}

TEST_F(MapIngest, TilesOfMixedSizeAreRefusedNamingThem) {
  write_tiles(dir_ / "xyz", false, 512);
  try {
    hopnav::build_map(options_for(at("xyz"), 1.0));
    FAIL() << "tiles of two sizes were accepted";
  } catch (const hopnav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("tiles of mixed size"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(kY0 + 1) + ".png"), std::string::npos) << e.what();
  }
  fs::create_directories(dir_ / "empty" / "3");
  EXPECT_THROW(hopnav::build_map(options_for(at("empty"), 1.0)), hopnav::Error);
}

// The demo raster (16 bits, UTM) tiled `copies` x `copies` times by a VRT.
std::string tiled_demo_vrt(const std::string& path, int copies) {
  const std::string source = hopnav::test::demo_map_raster();
  constexpr int kSide = 760;  // the demo raster's size
  std::ofstream v(path);
  v << "<VRTDataset rasterXSize=\"" << kSide * copies << "\" rasterYSize=\"" << kSide * copies << "\">\n"
    << "  <SRS>EPSG:32633</SRS>\n  <GeoTransform>340040, 10, 0, 5856800, 0, -10</GeoTransform>\n"
    << "  <VRTRasterBand dataType=\"UInt16\" band=\"1\">\n";
  for (int i = 0; i < copies; ++i) {
    for (int j = 0; j < copies; ++j) {
      v << "    <SimpleSource><SourceFilename relativeToVRT=\"0\">" << source
        << "</SourceFilename><SourceBand>1</SourceBand><SrcRect xOff=\"0\" yOff=\"0\" xSize=\"760\" ySize=\"760\"/>"
        << "<DstRect xOff=\"" << i * kSide << "\" yOff=\"" << j * kSide << "\" xSize=\"760\" ySize=\"760\"/></SimpleSource>\n";
    }
  }
  v << "  </VRTRasterBand>\n</VRTDataset>\n";
  return path;
}

// A child process ingests under RLIMIT_DATA (heap, anonymous mappings, stacks).
int ingest_in_child_under(rlim_t limit_bytes, const hopnav::MapOptions& o, const std::string& out) {
  const pid_t child = ::fork();
  if (child == 0) {
    const rlimit limit{limit_bytes, limit_bytes};
    ::setrlimit(RLIMIT_DATA, &limit);
    try {
      hopnav::ingest_map(o, out);
      ::_exit(0);
    } catch (...) {
      ::_exit(3);
    }
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

TEST_F(MapIngest, ALargeMosaicIngestsUnderAMemoryLimitNoWholeMapBufferFitsIn) {
  const std::string vrt = tiled_demo_vrt(at("tiled.vrt"), 12);  // 91 km square, 87 Mpx at 0.1 px/m
  hopnav::MapOptions o = options_for(vrt, 0.1);
  const hopnav::MapGrid grid = hopnav::plan_map_grid(o);
  const double pixels = static_cast<double>(grid.width) * grid.height;
  ASSERT_GT(pixels, 80e6);
  constexpr rlim_t kLimit = 320ULL << 20;
  // One float per map pixel (what the >8-bit stretch needed whole) would not fit.
  ASSERT_GT(pixels * sizeof(float), static_cast<double>(kLimit));
  ASSERT_EQ(ingest_in_child_under(kLimit, o, at("tiled.hopmap")), 0);
  const hopnav::Map map = hopnav::load_map_file(at("tiled.hopmap"));
  EXPECT_EQ(map.width(), grid.width);
  EXPECT_GT(cv::countNonZero(map.valid()), 0.9 * pixels);
  // The global search's levels, made strip by strip, equal the whole map halved.
  ASSERT_FALSE(map.levels().empty());
  const hopnav::PyramidLevel& coarsest = map.levels().back();
  const hopnav::PyramidLevel whole = hopnav::halve_map(map.grey(), map.valid(), coarsest.halvings);
  EXPECT_EQ(cv::norm(coarsest.grey, whole.grey, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(coarsest.valid, whole.valid, cv::NORM_INF), 0.0);
  // The stretch spans the grey range: the percentiles were found over all of it.
  double lo = 0, hi = 0;
  cv::minMaxLoc(map.grey(), &lo, &hi, nullptr, nullptr, map.valid());
  EXPECT_LE(lo, 1.0);
  EXPECT_GE(hi, 254.0);
}

TEST_F(MapIngest, ReingestingTheSameInputsReusesTheFileAndAChangeRewritesIt) {
  const std::string source = at("demo.tif");
  fs::copy_file(hopnav::test::demo_map_raster(), source);
  const hopnav::MapOptions o = options_for(source, 0.1);
  EXPECT_TRUE(hopnav::ingest_map(o, at("demo.hopmap")));
  EXPECT_FALSE(hopnav::ingest_map(o, at("demo.hopmap")));
  hopnav::MapOptions finer = o;
  finer.px_per_m = 0.05;
  EXPECT_TRUE(hopnav::ingest_map(finer, at("demo.hopmap")));
  // The same map through build_map from the file, and as the only "raster".
  const hopnav::Map from_file = hopnav::load_map_file(at("demo.hopmap"));
  hopnav::MapOptions as_raster;
  as_raster.rasters = {at("demo.hopmap")};
  const hopnav::Map again = hopnav::build_map(as_raster);
  EXPECT_EQ(again.grid(), from_file.grid());
  EXPECT_EQ(cv::norm(again.grey(), from_file.grey(), cv::NORM_INF), 0.0);
  // No temporary is left beside it.
  int files = 0;
  for ([[maybe_unused]] const auto& f : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 2);
}

TEST_F(MapIngest, AStreamedMapEqualsTheMapOfTheSameRasterOnItsGrid) {
  // Streamed strip by strip vs. the header's promise: the grid build_map plans.
  const hopnav::MapOptions o = options_for(hopnav::test::demo_map_raster(), 0.1);
  const hopnav::Map map = hopnav::build_map(o);
  EXPECT_EQ(map.grid(), hopnav::plan_map_grid(o));
  const nlohmann::json made = hopnav::read_map_file_header(
      [&] { hopnav::ingest_map(o, at("m.hopmap")); return at("m.hopmap"); }()).at("made");
  EXPECT_NEAR(made.at("coverage").get<double>(), cv::countNonZero(map.valid()) / static_cast<double>(map.grey().total()), 1e-9);
  EXPECT_EQ(made.at("stretch").size(), 2U);
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const hopnav::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST_F(MapIngest, BadInputsAreRefusedWithAMessageNamingThem) {
  // No georeference: a PNG without a world file.
  cv::imwrite(at("plain.png"), cv::Mat(64, 64, CV_8U, cv::Scalar(100)));
  EXPECT_NE(message_of([&] { hopnav::build_map(options_for(at("plain.png"), 1.0)); })
                .find("'" + at("plain.png") + "' has no georeference"),
            std::string::npos);
  // An unknown CRS: a world file and a .prj GDAL cannot read.
  cv::imwrite(at("odd.png"), cv::Mat(64, 64, CV_8U, cv::Scalar(100)));
  std::ofstream(at("odd.pgw")) << "1\n0\n0\n-1\n500000\n6000000\n";
  std::ofstream(at("odd.prj")) << "NOT A CRS\n";
  EXPECT_NE(message_of([&] { hopnav::build_map(options_for(at("odd.png"), 1.0)); }).find("odd.png"), std::string::npos);
  // An area outside the rasters.
  hopnav::MapOptions away = options_for(hopnav::test::demo_map_raster(), 0.1);
  away.area = hopnav::parse_map_area("10,10,10.1,10.1");
  EXPECT_NE(message_of([&] { hopnav::build_map(away); }).find("does not overlap"), std::string::npos);
  // An area larger than map.max_megapixels allows.
  hopnav::MapOptions big = options_for(hopnav::test::demo_map_raster(), 10.0);
  big.max_megapixels = 100.0;
  EXPECT_NE(message_of([&] { hopnav::build_map(big); }).find("max_megapixels"), std::string::npos);
  // A truncated file.
  fs::copy_file(hopnav::test::demo_map_raster(), at("cut.tif"));
  fs::resize_file(at("cut.tif"), fs::file_size(at("cut.tif")) / 2);
  const std::string cut = message_of([&] { hopnav::build_map(options_for(at("cut.tif"), 0.1)); });
  EXPECT_NE(cut.find("cut.tif"), std::string::npos) << cut;
  // A map file that is not one, and one cut short.
  std::ofstream(at("fake.hopmap")) << "not a map";
  hopnav::MapOptions fake;
  fake.file = at("fake.hopmap");
  EXPECT_NE(message_of([&] { hopnav::build_map(fake); }).find("fake.hopmap' is not a hopnav map file"), std::string::npos);
  // Bad areas.
  for (const char* text : {"1,2,3", "3,2,1,4", "10,20,30,200", "a,b,c,d", "1,2,3,4,5"}) {
    EXPECT_THROW(hopnav::parse_map_area(text), hopnav::Error) << text;
  }
  const auto area = hopnav::parse_map_area("60.40,22.46,60.41,22.47");
  ASSERT_TRUE(area.has_value());
  EXPECT_DOUBLE_EQ(area->west, 22.46);
  EXPECT_FALSE(hopnav::parse_map_area("").has_value());
}

TEST_F(MapIngest, AnAreaCutsTheMapToIt) {
  const hopnav::MapOptions whole = options_for(hopnav::test::demo_map_raster(), 0.1);
  const hopnav::Map map = hopnav::build_map(whole);
  const hopnav::LatLon a = map.pixel_to_latlon({100, 500}), b = map.pixel_to_latlon({400, 200});
  hopnav::MapOptions part = whole;
  part.area = hopnav::MapArea{a.lat, a.lon, b.lat, b.lon};
  const hopnav::Map cut = hopnav::build_map(part);
  EXPECT_NEAR(cut.width(), 300, 6);
  EXPECT_NEAR(cut.height(), 300, 6);
  // The same ground: the cut's middle is the whole map's pixel (250, 350).
  const cv::Point2d middle = map.latlon_to_pixel(cut.pixel_to_latlon({cut.width() / 2.0, cut.height() / 2.0}));
  EXPECT_NEAR(middle.x, 250, 3);
  EXPECT_NEAR(middle.y, 350, 3);
}

}  // namespace

namespace {

using ToolRun = hopnav::test::CommandRun;

ToolRun run(const std::string& command) { return hopnav::test::run_command(command); }

TEST_F(MapIngest, TheMapToolIngestsReusesDescribesAndRefuses) {
  const std::string tool = HOPNAV_MAP_BIN;
  const std::string out = at("demo.hopmap");
  const ToolRun first = run(tool + " ingest " + hopnav::test::demo_map_raster() + " --px-per-m 0.1 --out " + out);
  ASSERT_EQ(first.exit_code, 0) << first.out;
  EXPECT_NE(first.out.find("resampling 100 %"), std::string::npos) << first.out;  // progress in a log
  EXPECT_NE(first.out.find("wrote " + out + ": 785 x 785 px at 0.1 px/m, coverage 93.8 %"), std::string::npos)
      << first.out;
  const ToolRun again = run(tool + " ingest " + hopnav::test::demo_map_raster() + " --px-per-m 0.1 --out " + out);
  EXPECT_NE(again.out.find("reused (same inputs)"), std::string::npos) << again.out;
  const ToolRun info = run(tool + " info " + out);
  ASSERT_EQ(info.exit_code, 0) << info.out;
  EXPECT_NE(info.out.find("785 x 785 px (0.6 Mpx)"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("resolution   0.1 px/m"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find(hopnav::test::demo_map_raster()), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("\"stretch\""), std::string::npos) << info.out;
  const ToolRun bad = run(tool + " ingest " + at("missing.tif") + " --px-per-m 1 --out " + at("x.hopmap"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.out.find("missing.tif' does not exist"), std::string::npos) << bad.out;
  EXPECT_EQ(run(tool + " ingest --out " + at("x.hopmap")).exit_code, 1);
  EXPECT_EQ(run(tool + " info " + hopnav::test::demo_map_raster()).exit_code, 1);
}

}  // namespace

namespace {

TEST(MapPyramid, HalvingStripByStripEqualsHalvingTheWholeMap) {
  hopnav::MapOptions o;
  o.rasters = {hopnav::test::demo_map_raster()};
  o.px_per_m = 0.1;
  const hopnav::Map map = hopnav::build_map(o);  // 785 px: odd, with no data in its corners
  ASSERT_EQ(map.width() % 2, 1);
  ASSERT_LT(cv::countNonZero(map.valid()), static_cast<int>(map.valid().total()));
  const hopnav::PyramidLevel whole = hopnav::halve_map(map.grey(), map.valid(), 1);
  for (const int rows : {1, 2, 37, 100}) {
    for (int first = 0; first < whole.grey.rows; first += rows) {
      const int n = std::min(rows, whole.grey.rows - first);
      const cv::Range need = hopnav::halving_support(first, n, map.height());
      cv::Mat g, v;
      hopnav::halve_map_rows(map.grey().rowRange(need), map.valid().rowRange(need), need.start, map.height(), first, n, g,
                             v);
      ASSERT_EQ(cv::norm(g, whole.grey.rowRange(first, first + n), cv::NORM_INF), 0.0) << rows << " rows at " << first;
      ASSERT_EQ(cv::norm(v, whole.valid.rowRange(first, first + n), cv::NORM_INF), 0.0) << rows << " rows at " << first;
    }
  }
  // Too little context is refused rather than computed wrong.
  cv::Mat g, v;
  EXPECT_THROW(hopnav::halve_map_rows(map.grey().rowRange(100, 140), map.valid().rowRange(100, 140), 100, map.height(),
                                      50, 20, g, v),
               hopnav::Error);
}

TEST_F(MapIngest, AMapFileMadeWithADemHoldsItAndTheLocaliserTakesIt) {
  // A DEM over the demo map: a plane rising 20 m a km east, 10 m a km north, from 212 m.
  const hopnav::MapOptions plain = options_for(hopnav::test::demo_map_raster(), 0.1);
  const hopnav::MapGrid grid = hopnav::plan_map_grid(plain);
  const hopnav::MapGrid dem_grid = hopnav::map_terrain_grid(grid);
  cv::Mat heights(dem_grid.height, dem_grid.width, CV_32F);
  for (int r = 0; r < heights.rows; ++r) {
    for (int c = 0; c < heights.cols; ++c) {
      heights.at<float>(r, c) = static_cast<float>(212.0 + 0.02 * (c + 0.5) / dem_grid.px_per_m +
                                                   0.01 * (heights.rows - r - 0.5) / dem_grid.px_per_m);
    }
  }
  hopnav::write_terrain_geotiff(hopnav::Terrain(dem_grid, heights), at("dem.tif"));

  hopnav::MapOptions with_dem = plain;
  with_dem.dem = at("dem.tif");
  ASSERT_TRUE(hopnav::ingest_map(with_dem, at("m.hopmap")));
  EXPECT_FALSE(hopnav::ingest_map(with_dem, at("m.hopmap")));  // same map, same DEM: reused
  // The file holds the DEM as resampled onto its terrain grid, in the DEM's metres.
  const std::optional<hopnav::Terrain> held = hopnav::load_map_file_terrain(at("m.hopmap"));
  ASSERT_TRUE(held);
  EXPECT_EQ(held->grid(), dem_grid);
  const hopnav::Terrain direct = hopnav::load_terrain(at("dem.tif"), dem_grid);
  EXPECT_LT(cv::norm(held->heights(), direct.heights(), cv::NORM_INF), 1e-3);
  EXPECT_NEAR(held->mean(), direct.mean(), 1e-3);
  EXPECT_GT(held->highest() - held->lowest(), 100.0);  // the plane's rise over the 78 km map

  // The localiser takes it as map.dem when the configuration names none,
  // from map.file or from the map file given as the only raster.
  hopnav::MapOptions by_file;
  by_file.file = at("m.hopmap");
  by_file.dem_altitude_zero_m = 212.0;
  hopnav::MapOptions as_raster;
  as_raster.rasters = {at("m.hopmap")};
  as_raster.dem_altitude_zero_m = 212.0;
  for (const hopnav::MapOptions& o : {by_file, as_raster}) {
    const std::shared_ptr<const hopnav::Terrain> t = hopnav::load_map_terrain(o, grid);
    ASSERT_TRUE(t);
    const cv::Point2d east_north(grid.origin_east + 1000.0, grid.origin_north - 1000.0);
    EXPECT_NEAR(t->height_at(east_north), direct.height_at(east_north) - 212.0, 1e-3);
  }
  // A map file made without one holds none, and the localiser gets none from it.
  ASSERT_TRUE(hopnav::ingest_map(plain, at("plain.hopmap")));
  EXPECT_FALSE(hopnav::load_map_file_terrain(at("plain.hopmap")));
  hopnav::MapOptions plain_file;
  plain_file.file = at("plain.hopmap");
  EXPECT_EQ(hopnav::load_map_terrain(plain_file, grid), nullptr);
  // Another DEM makes another file.
  fs::copy_file(at("dem.tif"), at("dem2.tif"));
  with_dem.dem = at("dem2.tif");
  EXPECT_TRUE(hopnav::ingest_map(with_dem, at("m.hopmap")));

  // The tool: --dem, and info describes it.
  const std::string tool = HOPNAV_MAP_BIN;
  const ToolRun made = run(tool + " ingest " + hopnav::test::demo_map_raster() + " --px-per-m 0.1 --dem " +
                           at("dem.tif") + " --out " + at("t.hopmap"));
  ASSERT_EQ(made.exit_code, 0) << made.out;
  const ToolRun info = run(tool + " info " + at("t.hopmap"));
  EXPECT_NE(info.out.find("terrain      " + std::to_string(dem_grid.width) + " x " +
                             std::to_string(dem_grid.height) + " posts every 10 m from " + at("dem.tif")),
            std::string::npos)
      << info.out;
  const ToolRun missing = run(tool + " ingest " + hopnav::test::demo_map_raster() + " --px-per-m 0.1 --dem " +
                              at("none.tif") + " --out " + at("u.hopmap"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.out.find("none.tif' does not exist"), std::string::npos) << missing.out;
}

}  // namespace
