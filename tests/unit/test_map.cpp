#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include <gdal.h>
#include <gdal_utils.h>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "support/map_checks.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using hopnav::LatLon;
using hopnav::test::valid_at;

namespace {

hopnav::MapOptions demo_options() {
  hopnav::MapOptions o;
  o.rasters = {hopnav::test::demo_map_raster()};
  o.nodata = 0.0;
  return o;
}

// Corners of the demo raster (UTM 33N 340040/5856800 and 347640/5849200),
// converted to lat/lon with gdaltransform, independently of our code.
constexpr LatLon kDemoUpperLeft{52.8371722974296, 12.6252043990672};
constexpr LatLon kDemoLowerRight{52.7711061649221, 12.741479028676};


std::string error_of(const hopnav::MapOptions& o) {
  try {
    hopnav::build_map(o);
  } catch (const hopnav::Error& e) {
    return e.what();
  }
  return "";
}

class MapErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hopnav_map_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    cv::Mat img(64, 64, CV_8UC1);
    cv::randu(img, 0, 255);
    cv::imwrite((dir_ / "frame.png").string(), img);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  hopnav::MapOptions options_for(const std::string& name) {
    hopnav::MapOptions o;
    o.rasters = {(dir_ / name).string()};
    return o;
  }
  fs::path dir_;
};

const char* kUtm33Prj =
    R"(PROJCS["WGS_1984_UTM_Zone_33N",GEOGCS["GCS_WGS_1984",DATUM["D_WGS_1984",SPHEROID["WGS_1984",6378137.0,298.257223563]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]],PROJECTION["Transverse_Mercator"],PARAMETER["False_Easting",500000.0],PARAMETER["False_Northing",0.0],PARAMETER["Central_Meridian",15.0],PARAMETER["Scale_Factor",0.9996],PARAMETER["Latitude_Of_Origin",0.0],UNIT["Meter",1.0]])";

}  // namespace

TEST(Map, DemoMapIsOnALocalMetricGrid) {
  const hopnav::Map map = hopnav::build_map(demo_options());
  // The finest input is 10 m; UTM's scale here differs from true metres by < 0.02 %.
  EXPECT_NEAR(map.px_per_m(), 0.1, 0.1 * 2e-4);
  // 760 x 760 px of UTM rotated by the grid convergence (about 1.85 deg) onto true north.
  EXPECT_GT(map.width(), 760);
  EXPECT_LT(map.width(), 800);
  EXPECT_NEAR(map.grid().centre.lat, (kDemoUpperLeft.lat + kDemoLowerRight.lat) / 2, 0.01);
  EXPECT_NEAR(map.grid().centre.lon, (kDemoUpperLeft.lon + kDemoLowerRight.lon) / 2, 0.01);
}

TEST(Map, KnownCornersLandOnTheEdgeOfTheData) {
  const hopnav::Map map = hopnav::build_map(demo_options());
  const cv::Point2d ul = map.latlon_to_pixel(kDemoUpperLeft);
  const cv::Point2d lr = map.latlon_to_pixel(kDemoLowerRight);
  // 2 map px (20 m) inside each corner there is data, 2 px outside there is none.
  const cv::Point2d inward = (lr - ul) / cv::norm(lr - ul) * 2.0;
  EXPECT_TRUE(valid_at(map, ul + inward));
  EXPECT_FALSE(valid_at(map, ul - inward));
  EXPECT_TRUE(valid_at(map, lr - inward));
  EXPECT_FALSE(valid_at(map, lr + inward));
  // Diagonal of a 7600 m square, in metres of the grid: within 0.05 %.
  EXPECT_NEAR(cv::norm(lr - ul) / map.px_per_m(), 7600.0 * std::sqrt(2.0), 7600.0 * std::sqrt(2.0) * 5e-4);
}

TEST(Map, PixelAndLatLonRoundTrip) {
  const hopnav::Map map = hopnav::build_map(demo_options());
  for (const cv::Point2d p : {cv::Point2d(0, 0), cv::Point2d(123.25, 456.5), cv::Point2d(780, 10)}) {
    const LatLon ll = map.pixel_to_latlon(p);
    const cv::Point2d back = map.latlon_to_pixel(ll);
    EXPECT_NEAR(back.x, p.x, 1e-6);
    EXPECT_NEAR(back.y, p.y, 1e-6);
  }
  // Grid north is true north at the projection's origin: straight up from it
  // the longitude stays the same.
  const cv::Point2d c = map.local_to_pixel({0.0, 0.0});
  EXPECT_NEAR(map.pixel_to_latlon(c).lon, map.grid().centre.lon, 1e-9);
  EXPECT_NEAR(map.pixel_to_latlon(c - cv::Point2d(0, 300)).lon, map.grid().centre.lon, 1e-9);
  EXPECT_GT(map.pixel_to_latlon(c - cv::Point2d(0, 300)).lat, map.grid().centre.lat);
  EXPECT_THROW(map.latlon_to_pixel({NAN, 12.0}), hopnav::Error);
}

TEST(Map, SixteenBitInputIsStretchedToEightBits) {
  const hopnav::Map map = hopnav::build_map(demo_options());
  double lo = 0, hi = 0;
  cv::minMaxLoc(map.grey(), &lo, &hi, nullptr, nullptr, map.valid());
  EXPECT_LE(lo, 5.0);
  EXPECT_GE(hi, 250.0);
  // Outside the rotated footprint there is no data.
  EXPECT_EQ(map.valid().at<uchar>(0, 0), 0);
  EXPECT_EQ(map.valid().at<uchar>(map.height() / 2, map.width() / 2), 255);
}

TEST(Map, OtherImageryGoesOntoTheSameGrid) {
  const hopnav::Map map = hopnav::build_map(demo_options());
  hopnav::MapOptions world = demo_options();
  world.rasters = {hopnav::test::demo_world_raster()};
  const hopnav::Map other = hopnav::build_map_on_grid(world, map.grid());
  EXPECT_TRUE(other.grid() == map.grid());
  EXPECT_EQ(cv::countNonZero(other.valid() != map.valid()), 0);
}

TEST(Map, ChosenResolutionIsUsed) {
  hopnav::MapOptions o = demo_options();
  o.px_per_m = 0.05;
  const hopnav::Map map = hopnav::build_map(o);
  EXPECT_EQ(map.px_per_m(), 0.05);
  EXPECT_NEAR(map.width(), 393, 2);
}

TEST_F(MapErrors, MissingFileIsNamed) {
  const std::string e = error_of(options_for("nope.tif"));
  EXPECT_NE(e.find("nope.tif"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

TEST_F(MapErrors, NonRasterIsNamed) {
  write("junk.tif", "this is not a tiff");
  const std::string e = error_of(options_for("junk.tif"));
  EXPECT_NE(e.find("junk.tif"), std::string::npos) << e;
  EXPECT_NE(e.find("not a raster GDAL can read"), std::string::npos) << e;
}

TEST_F(MapErrors, RasterWithoutGeoreferenceIsNamed) {
  const std::string e = error_of(options_for("frame.png"));
  EXPECT_NE(e.find("frame.png"), std::string::npos) << e;
  EXPECT_NE(e.find("no georeference"), std::string::npos) << e;
}

TEST_F(MapErrors, WorldFileWithoutCrsIsNamed) {
  write("frame.pgw", "10\n0\n0\n-10\n340045\n5856795\n");
  const std::string e = error_of(options_for("frame.png"));
  EXPECT_NE(e.find("no CRS"), std::string::npos) << e;
}

TEST_F(MapErrors, UnknownCrsIsNamed) {
  write("frame.pgw", "10\n0\n0\n-10\n340045\n5856795\n");
  write("frame.prj", "PROJCS[\"made up\", nonsense");
  const std::string e = error_of(options_for("frame.png"));
  EXPECT_NE(e.find("frame.prj"), std::string::npos) << e;
  EXPECT_NE(e.find("not understood"), std::string::npos) << e;
}

TEST_F(MapErrors, WorldFilePlusPrjLoads) {
  // PNG + world file + ESRI .prj, without GDAL's .aux.xml: the .prj is read by us.
  write("frame.pgw", "10\n0\n0\n-10\n340045\n5856795\n");
  write("frame.prj", kUtm33Prj);
  const hopnav::Map map = hopnav::build_map(options_for("frame.png"));
  EXPECT_NEAR(map.px_per_m(), 0.1, 1e-4);
  const cv::Point2d ul = map.latlon_to_pixel(kDemoUpperLeft);  // the same UTM corner
  const cv::Point2d inward(1.5, 1.5);
  EXPECT_TRUE(valid_at(map, ul + inward));
  EXPECT_FALSE(valid_at(map, ul - inward));
}

TEST(Map, GridFinerThanTheBoundAllowsIsRefusedBeforeAnyAllocation) {
  // 100 px/m over the demo's 7.85 km: 6 * 10^11 pixels, said as an error
  // at once instead of an allocation that takes the machine down.
  hopnav::MapOptions o = demo_options();
  o.px_per_m = 100.0;
  const std::string e = error_of(o);
  EXPECT_NE(e.find("max_megapixels = 300 Mpx"), std::string::npos) << e;
}

TEST(Map, GridLargerThanTheBoundIsRefusedAndTheBoundIsAConfigKey) {
  hopnav::MapOptions o = demo_options();
  o.max_megapixels = 0.5;  // the demo map is 785 x 785 = 0.62 Mpx
  EXPECT_THROW(hopnav::build_map(o), hopnav::Error);
  o.max_megapixels = 0.7;
  EXPECT_EQ(hopnav::build_map(o).width(), 785);
  nlohmann::json j = {{"rasters", {"a.tif"}}, {"max_megapixels", -1}};
  hopnav::JsonReader in(j, "map");
  EXPECT_THROW(o.read(in), hopnav::Error);
}

TEST_F(MapErrors, JpegWithWorldFileLoads) {
  cv::Mat img(64, 64, CV_8UC3);
  cv::randu(img, 0, 255);
  cv::imwrite((dir_ / "photo.jpg").string(), img);
  write("photo.jgw", "10\n0\n0\n-10\n340045\n5856795\n");
  write("photo.prj", kUtm33Prj);
  const hopnav::Map map = hopnav::build_map(options_for("photo.jpg"));
  EXPECT_TRUE(valid_at(map, map.latlon_to_pixel(kDemoUpperLeft) + cv::Point2d(1.5, 1.5)));
}

TEST_F(MapErrors, VirtualRasterLoadsLikeItsSource) {
  // A GDAL VRT of the demo raster: the same map, through the VRT driver.
  const std::string vrt = (dir_ / "demo.vrt").string();
  GDALAllRegister();
  GDALDatasetH src = GDALOpen(hopnav::test::demo_map_raster().c_str(), GA_ReadOnly);
  ASSERT_NE(src, nullptr);
  GDALDatasetH out = GDALBuildVRT(vrt.c_str(), 1, &src, nullptr, nullptr, nullptr);
  ASSERT_NE(out, nullptr);
  GDALClose(out);
  GDALClose(src);
  hopnav::MapOptions o = demo_options();
  const hopnav::Map direct = hopnav::build_map(o);
  o.rasters = {vrt};
  const hopnav::Map virtual_map = hopnav::build_map(o);
  ASSERT_TRUE(direct.grid() == virtual_map.grid());
  EXPECT_EQ(cv::countNonZero(direct.grey() != virtual_map.grey()), 0);
}

TEST(Map, EmptyRasterListIsAnError) {
  EXPECT_NE(error_of(hopnav::MapOptions{}).find("no rasters"), std::string::npos);
}
