// The standard scenarios of config/scenarios/ on the shared real data.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/eval/evaluator.hpp"
#include "hopnav/sim/dataset.hpp"
#include "hopnav/sim/simulator.hpp"
#include "hopnav/sim/trajectory.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

TEST(SharedScenarios, EveryStandardScenarioLoadsUnderItsName) {
  HOPNAV_REQUIRE_SHARED_DATA();
  for (const char* name : {"turku-single", "levir-2date", "sentinel-2date", "demo", "levir-high", "levir-low",
                           "levir-hills", "clean/turku-single", "clean/levir-2date", "clean/sentinel-2date",
                           "clean/levir-high", "clean/levir-low"}) {
    const hopnav::Scenario s =
        hopnav::Scenario::load(hopnav::test::repo_path(std::string("config/scenarios/") + name + ".json"));
    const std::string stem = fs::path(name).filename().string();
    EXPECT_EQ(s.name, stem);
    // The standard flights use the realistic profile, their clean/ twins and the demo the clean one.
    const bool clean = std::string(name).rfind("clean/", 0) == 0 || stem == "demo";
    EXPECT_EQ(s.noise_profile, clean ? "clean" : "realistic") << name;
    for (const auto& r : s.map.rasters) EXPECT_TRUE(fs::exists(r)) << r;
    for (const auto& r : s.world.rasters) EXPECT_TRUE(fs::exists(r)) << r;
    if (s.trajectory.kind == "log") {
      EXPECT_TRUE(fs::exists(s.trajectory.file)) << s.trajectory.file;
    }
  }
}

TEST(SharedScenarios, ImavLogAirbornePartMatchesItsNotes) {
  HOPNAV_REQUIRE_SHARED_DATA();
  hopnav::TrajectoryOptions o;
  o.file = hopnav::test::shared_path("imav2014-flight/uavpose_subset.txt");
  const auto poses = hopnav::load_imav_log(o);
  // NOTES.md: airborne (D < -5 m) from t2 546.7 to 1228.1 s; repeated times dropped.
  EXPECT_NEAR(poses.front().t, 546.7, 0.1);
  EXPECT_NEAR(poses.back().t, 1228.1, 0.1);
  for (size_t i = 1; i < poses.size(); ++i) ASSERT_GT(poses[i].t, poses[i - 1].t);
  EXPECT_GT(poses.size(), 3000u);
  double lowest = 0;
  for (const auto& p : poses) lowest = std::min(lowest, p.down);
  EXPECT_NEAR(lowest, -88.8, 0.1);
  o.airborne_only = false;
  o.from_index = 1723;
  o.to_index = 1800;
  const auto part = hopnav::load_imav_log(o);
  EXPECT_LT(part.size(), 80u);
}

TEST(SharedScenarios, TurkuFlightIsPlacedOnTheMapAndRendered) {
  HOPNAV_REQUIRE_SHARED_DATA();
  nlohmann::json j = hopnav::read_json_file(hopnav::test::repo_path("config/scenarios/turku-single.json"));
  j["max_frames"] = 25;
  j["trajectory"]["from_index"] = 2400;  // cruising, not the take-off
  j["trajectory"]["to_index"] = 2600;
  const hopnav::Scenario s = hopnav::Scenario::from_json(j, hopnav::test::repo_path("config/scenarios"));
  const fs::path out = fs::temp_directory_path() / ("hopnav_turku_" + std::to_string(::getpid()));
  const auto summary = hopnav::simulate(s, out.string(), nullptr);
  const hopnav::Dataset d = hopnav::read_dataset(out.string());
  EXPECT_EQ(summary.frames, 25);
  EXPECT_EQ(d.frames.size(), 25u);
  // The paper's flight: 60-90 m up, so a 640 px frame covers about 85-120 m.
  EXPECT_GT(summary.mean_altitude_m, 50.0);
  EXPECT_LT(summary.mean_altitude_m, 95.0);
  EXPECT_EQ(d.meta["map"]["px_per_m"], 3.15);
  // The Turku tiles are colour: so are the frames.
  EXPECT_EQ(d.meta["camera"]["encoding"], "bgr8");
  EXPECT_EQ(cv::imread(d.frame_path(d.frames.front()), cv::IMREAD_UNCHANGED).type(), CV_8UC3);
  for (const auto& g : d.groundtruth) {
    EXPECT_NEAR(g.lat, 60.4025, 0.002);  // over the Turku block
    EXPECT_NEAR(g.lon, 22.466, 0.004);
  }
  fs::remove_all(out);
}

// The paper's own altitudes (60-90 m) over LEVIR's two dates on a 2 px/m map,
// with the default configuration and nothing else: the window follows each
// frame's footprint, so no frame goes unregistered for its window (before,
// every frame held too little ground for the one 192-px window), a good
// share of the frames is registered, and no fix is far off. (Optical flow
// alone from the same first fix barely drifts over 12 s of a rendered flight,
// so it is no yardstick here; the whole flight's is in docs/evaluation.md.)
// The clean profile's flight (the realistic one flies this stretch, the log's
// most aggressive manoeuvre, with its flow breaking under the rolling shutter
// and the AHRS errors: docs/evaluation.md has that whole flight).
//
// Its first fix is right (1 m off) but does not stand out of the map (PSR
// 4.9, localizer.first_fix_min_psr is 6), and the vehicle cruises slowly
// here: the default holds the track unpublished until a second look at the
// whole map finds the same place, 4.2 s later (frame 27 of 60, against 6;
// with other ground only it waited for frame 55), and what it then publishes
// is right. The share registered is measured with the track published from
// its first fix (the rule off), the same searches otherwise.
// Measured: 15 of 53 frames registered, largest error 4.7 m.
TEST(SharedScenarios, LowAltitudeTwoDateFlightRegistersWithTheDefaultConfig) {
  HOPNAV_REQUIRE_SHARED_DATA();
  nlohmann::json j = hopnav::read_json_file(hopnav::test::repo_path("config/scenarios/clean/levir-2date.json"));
  j["max_frames"] = 60;
  j["trajectory"]["from_index"] = 3200;  // cruising over the first tile
  j["trajectory"]["to_index"] = 3600;
  const hopnav::Scenario s = hopnav::Scenario::from_json(j, hopnav::test::repo_path("config/scenarios/clean"));
  const fs::path out = fs::temp_directory_path() / ("hopnav_levir_low_" + std::to_string(::getpid()));
  const auto summary = hopnav::simulate(s, out.string(), nullptr);
  EXPECT_LT(summary.mean_altitude_m, 95.0);
  const hopnav::Dataset d = hopnav::read_dataset(out.string());
  const hopnav::Map map = hopnav::dataset_map(d);
  const hopnav::HopConfig defaults = hopnav::HopConfig::from_preset("hopnav");
  const hopnav::MethodReport hop = hopnav::run_method("hop", d, map, defaults, nullptr);
  hopnav::HopConfig published_at_once = defaults;
  published_at_once.localizer.first_fix_min_psr = 0.0;
  const hopnav::MethodReport at_once = hopnav::run_method("hop", d, map, published_at_once, nullptr);
  fs::remove_all(out);
  for (const auto* r : {&hop, &at_once}) {
    std::printf("levir at %.0f m: first position at frame %d, %d of %d frames registered, RMSE %.2f m, "
                "largest %.2f m, wrong fixes %d\n",
                summary.mean_altitude_m, r->first_fix_frame, r->registered, r->scored, r->rmse_m, r->max_m,
                r->wrong_fixes);
    EXPECT_EQ(r->rejected.count("registration_frame_does_not_cover_the_window"), 0u);
    EXPECT_EQ(r->windows.count(0), 0u) << "a frame was not matched for its window";
    EXPECT_GT(r->scored, 0) << "nothing was published";
    EXPECT_LT(r->max_m, 8.0);
    EXPECT_EQ(r->wrong_fixes, 0);
  }
  EXPECT_GT(at_once.scored, 40) << "the first fix came late";
  EXPECT_GE(at_once.registered, at_once.scored / 4) << "registered " << at_once.registered << " of " << at_once.scored;
  // The rule changed when the track is published, not where it is.
  EXPECT_LE(hop.scored, at_once.scored);
  EXPECT_GE(hop.first_fix_frame, at_once.first_fix_frame);
}
