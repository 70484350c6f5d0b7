// The same real imagery (four Turku tiles) as GeoTIFF, VRT, MBTiles,
// GeoPackage and a gdal2tiles XYZ folder ingests to maps equal within
// resampling tolerance, and a window found on one is found at the same
// place on the others.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "hopnav/features/cfog.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

// Coarser than the tiles' ~7.4 px/m, so every format is area-averaged alike.
constexpr double kPxPerM = 3.0;
constexpr int kWindow = 160, kReach = 24;

class SharedMapFormats : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string turku = hopnav::test::shared_path("turku");
    if (!fs::exists(turku + "/sat_map_00.png")) return;
    dir_ = fs::temp_directory_path() / ("hopnav-formats-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::string tiles;
    for (const char* t : {"00", "01", "02", "03"}) tiles += " " + turku + "/sat_map_" + t + ".png";
    const std::string d = dir_.string();
    // The formats a GIS or a field tool exports; gdal2tiles' zoom 18 (~3.4
    // px/m here) is the coarsest as fine as the map, 17 is there too.
    const std::string script = "set -e; cd " + d + "; gdalbuildvrt -q turku.vrt" + tiles +
                               "; gdal_translate -q -co TILED=YES turku.vrt turku.tif"
                               "; gdal_translate -q -of MBTiles turku.vrt turku.mbtiles"
                               "; gdal_translate -q -of GPKG turku.vrt turku.gpkg"
                               "; gdal2tiles.py -q -z 17-18 --xyz --processes=2 turku.vrt xyz > gdal2tiles.log 2>&1";
    made_ = std::system(("bash -c '" + script + "'").c_str()) == 0;
  }
  static void TearDownTestSuite() {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  void SetUp() override {
    if (dir_.empty()) HOPNAV_SKIP_WITHOUT_SHARED("../shared/data/turku is absent");
    ASSERT_TRUE(made_) << "the formats could not be made with GDAL's tools (gdal2tiles.py needs python3-gdal)";
  }
  static hopnav::MapOptions options_for(const std::string& name) {
    hopnav::MapOptions o;
    o.rasters = {(dir_ / name).string()};
    o.px_per_m = kPxPerM;
    return o;
  }
  static fs::path dir_;
  static bool made_;
};
fs::path SharedMapFormats::dir_;
bool SharedMapFormats::made_ = false;

// Where the reference map's window at `at` lies in `other`'s square around it.
cv::Point2d found_at(const hopnav::Map& reference, const hopnav::Map& other, cv::Point at) {
  const hopnav::CfogOptions o;
  const int border = hopnav::cfog_reach_px(o);
  const auto cut = [&](const hopnav::Map& m, cv::Rect r) {
    const cv::Rect with_border(r.x - border, r.y - border, r.width + 2 * border, r.height + 2 * border);
    std::vector<cv::Mat> cube = hopnav::cfog_cube(m.grey()(with_border), o, m.valid()(with_border));
    for (cv::Mat& p : cube) p = p(cv::Rect(border, border, r.width, r.height));
    return cube;
  };
  const auto templ = cut(reference, cv::Rect(at, cv::Size(kWindow, kWindow)));
  const auto search = cut(other, cv::Rect(at - cv::Point(kReach, kReach), cv::Size(kWindow + 2 * kReach, kWindow + 2 * kReach)));
  const hopnav::CfogMatch m = hopnav::cfog_match(search, templ, o);
  EXPECT_TRUE(m.found);
  return m.top_left + cv::Point2d(at.x - kReach, at.y - kReach);
}

TEST_F(SharedMapFormats, EveryFormatIngestsToTheSameMapAndTheSamePlaces) {
  const hopnav::Map reference = hopnav::build_map(options_for("turku.tif"));
  ASSERT_GT(reference.width(), 1000);
  const int w = reference.width(), h = reference.height();
  const std::vector<cv::Point> windows = {{100, 100}, {w / 2 - 80, h / 2 - 80}, {w - 300, 120}, {150, h - 300}};
  for (const char* name : {"turku.vrt", "turku.mbtiles", "turku.gpkg", "xyz"}) {
    SCOPED_TRACE(name);
    const hopnav::Map map = hopnav::build_map_on_grid(options_for(name), reference.grid());
    const cv::Mat both = reference.valid() & map.valid();
    // The web-Mercator formats are resampled twice (to EPSG:3857, then onto
    // the grid): their edges may lose a pixel or two, nothing more.
    EXPECT_GT(cv::countNonZero(both), 0.99 * cv::countNonZero(reference.valid()));
    cv::Mat difference;
    cv::absdiff(reference.grey(), map.grey(), difference);
    const double mean_difference = cv::mean(difference, both)[0];
    // 0.8-0.9 for MBTiles and GeoPackage; the XYZ folder's zoom 18 (3.4 px/m) is resampled
    // once more onto 3 px/m: 3.7 measured.
    EXPECT_LT(mean_difference, 6.0) << "grey levels";
    double worst_px = 0.0;
    for (const cv::Point at : windows) {
      const cv::Point2d found = found_at(reference, map, at);
      EXPECT_NEAR(found.x, at.x, 0.5) << "window at " << at;
      EXPECT_NEAR(found.y, at.y, 0.5) << "window at " << at;
      worst_px = std::max({worst_px, std::abs(found.x - at.x), std::abs(found.y - at.y)});
    }
    std::printf("%-14s common valid %.4f, mean |grey difference| %.2f, worst window offset %.3f px\n", name,
                cv::countNonZero(both) / static_cast<double>(cv::countNonZero(reference.valid())), mean_difference,
                worst_px);
  }
}

}  // namespace
