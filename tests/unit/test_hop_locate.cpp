#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "hopnav/geo/map_builder.hpp"
#include "support/command_run.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

using CliRun = hopnav::test::CommandRun;

CliRun run(const std::string& args) { return hopnav::test::run_command(std::string(HOP_LOCATE_BIN) + " " + args); }

class HopLocate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("hopnav_locate_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    hopnav::MapOptions o;
    o.rasters = {hopnav::test::demo_map_raster()};
    o.nodata = 0.0;
    const hopnav::Map map = hopnav::build_map(o);
    o.rasters = {hopnav::test::demo_world_raster()};
    const hopnav::Map world = hopnav::build_map_on_grid(o, map.grid());
    // A 208 px frame of the second date; its 192 px window's centre is at truth_.
    cv::imwrite((dir_ / "frame.png").string(), world.grey()(cv::Rect(380, 300, 208, 208)));
    truth_ = map.pixel_to_latlon({380 + 8 + 95.5, 300 + 8 + 95.5});
    cv::Mat noise(208, 208, CV_8UC1);
    cv::RNG(9).fill(noise, cv::RNG::UNIFORM, 0, 256);
    cv::imwrite((dir_ / "noise.png").string(), noise);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::string map_arg() { return "--map " + hopnav::test::demo_map_raster(); }
  static std::string image(const std::string& name) { return " --image " + (dir_ / name).string(); }

  static fs::path dir_;
  static hopnav::LatLon truth_;
};
fs::path HopLocate::dir_;
hopnav::LatLon HopLocate::truth_;

double metres_between(hopnav::LatLon a, hopnav::LatLon b) {
  const double k = 111320.0;
  return std::hypot((a.lat - b.lat) * k, (a.lon - b.lon) * k * std::cos(a.lat * CV_PI / 180));
}

}  // namespace

TEST_F(HopLocate, GlobalSearchFixesTheFrameAsJson) {
  const CliRun r = run(map_arg() + image("frame.png") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "fixed");
  EXPECT_EQ(j["level"], "global");
  for (const char* key : {"lat", "lon", "map_x", "map_y", "md", "psr"}) EXPECT_TRUE(j[key].is_number()) << key;
  // Within 40 m (4 px): the dates differ by a ~20 m georeference shift.
  EXPECT_LT(metres_between({j["lat"], j["lon"]}, truth_), 40.0);
}

TEST_F(HopLocate, NearUsesTheLocalSearch) {
  char near[64];
  std::snprintf(near, sizeof near, " --near %.7f,%.7f", truth_.lat + 0.0008, truth_.lon - 0.001);
  const CliRun r = run(map_arg() + image("frame.png") + near + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["level"] == "coarse" || j["level"] == "fine") << j;
  EXPECT_LT(metres_between({j["lat"], j["lon"]}, truth_), 40.0);
}

TEST_F(HopLocate, TextOutputNamesEveryField) {
  const CliRun r = run(map_arg() + image("frame.png"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* key : {"status: fixed", "lat:", "lon:", "md:", "psr:", "level: global"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  }
}

TEST_F(HopLocate, NoiseIsRejectedAsOutlierWithExitTwo) {
  const CliRun r = run(map_arg() + image("noise.png") + " --json --preset paper");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "outlier");
}

TEST_F(HopLocate, ErrorsExitOneWithAMessage) {
  CliRun r = run("--map /nonexistent/map.tif" + image("frame.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("/nonexistent/map.tif"), std::string::npos) << r.out;
  r = run(map_arg() + image("frame.png") + " --near 52.8");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("LAT,LON"), std::string::npos) << r.out;
  r = run(map_arg() + image("frame.png") + " --near 10.0,10.0");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("outside the map"), std::string::npos) << r.out;
  r = run(map_arg() + " --image /nonexistent.png");
  EXPECT_EQ(r.exit_code, 1);
  r = run(map_arg() + image("frame.png") + " --bogus");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("unknown option"), std::string::npos) << r.out;
  EXPECT_EQ(run("--help").exit_code, 0);
}
