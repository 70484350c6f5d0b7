#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/core/error.hpp"
#include "support/test_data.hpp"

using hopnav::HopConfig;
using nlohmann::json;

namespace {
// The message of the hopnav::Error that `f` raises ("" if none).
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const hopnav::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, PaperPresetHasThePapersValues) {
  const HopConfig c = HopConfig::from_preset("paper");
  EXPECT_EQ(c.hog.cell, 32);
  EXPECT_EQ(c.hog.block, 64);
  EXPECT_EQ(c.hog.stride, 32);
  EXPECT_EQ(c.hog.bins, 9);
  EXPECT_EQ(c.hog.window, 192);  // the valid OpenCV window nearest the paper's 180 px crop
  EXPECT_EQ(c.search.particles, 50);
  EXPECT_EQ(c.search.coarse_side, 40);
  EXPECT_EQ(c.search.coarse_step, 4);
  EXPECT_EQ(c.search.fine_side, 20);
  EXPECT_EQ(c.search.fine_step, 1);
  EXPECT_DOUBLE_EQ(c.search.sigma, 0.01);
  EXPECT_DOUBLE_EQ(c.search.distance_threshold, 0.75);
  EXPECT_EQ(c.search.refine, "none");
  // The paper's loop: the frame that needs a global search waits for it.
  EXPECT_EQ(c.localizer.search_worker.schedule, "inline");
  EXPECT_EQ(HopConfig::from_preset("hopnav").localizer.search_worker.schedule, "background");
}

TEST(Config, RepositoryConfigFilesLoad) {
  const HopConfig def = HopConfig::load(hopnav::test::repo_path("config/default.json"));
  EXPECT_EQ(def.preset, "hopnav");
  ASSERT_EQ(def.map.rasters.size(), 1u);
  EXPECT_TRUE(std::filesystem::exists(def.map.rasters[0])) << def.map.rasters[0];
  ASSERT_TRUE(def.map.nodata.has_value());
  EXPECT_EQ(*def.map.nodata, 0.0);

  const HopConfig paper = HopConfig::load(hopnav::test::repo_path("config/paper.json"));
  const HopConfig preset = HopConfig::from_preset("paper");
  EXPECT_EQ(paper.hog.to_json(), preset.hog.to_json());
  EXPECT_EQ(paper.search.to_json(), preset.search.to_json());
}

TEST(Config, EchoRoundTrips) {
  const HopConfig c = HopConfig::load(hopnav::test::repo_path("config/default.json"));
  const HopConfig again = HopConfig::from_json(c.to_json(), "/");
  EXPECT_EQ(again.to_json(), c.to_json());
}

TEST(Config, KeysOverrideThePreset) {
  const HopConfig c = HopConfig::from_json(
      json{{"preset", "paper"}, {"search", {{"particles", 80}}}, {"hog", {{"window", 160}}}}, ".");
  EXPECT_EQ(c.search.particles, 80);
  EXPECT_EQ(c.hog.window, 160);
  EXPECT_EQ(c.hog.cell, 32);
}

TEST(Config, UnknownKeyIsAnErrorNamingIt) {
  EXPECT_NE(error_of([] { HopConfig::from_json(json{{"search", {{"particle", 50}}}}, "."); })
                .find("'search.particle'"),
            std::string::npos);
  EXPECT_NE(error_of([] { HopConfig::from_json(json{{"serach", json::object()}}, "."); }).find("'serach'"),
            std::string::npos);
}

TEST(Config, WrongTypeIsAnErrorNamingTheKey) {
  const std::string e = error_of([] { HopConfig::from_json(json{{"search", {{"sigma", "small"}}}}, "."); });
  EXPECT_NE(e.find("'search.sigma'"), std::string::npos) << e;
  EXPECT_NE(e.find("number"), std::string::npos) << e;
  EXPECT_NE(error_of([] { HopConfig::from_json(json{{"search", {{"particles", 50.5}}}}, "."); })
                .find("'search.particles' must be an integer"),
            std::string::npos);
  EXPECT_NE(error_of([] { HopConfig::from_json(json{{"map", 3}}, "."); }).find("'map' must be a JSON object"),
            std::string::npos);
}

TEST(Config, OutOfRangeIsAnErrorNamingTheKey) {
  const std::string e =
      error_of([] { HopConfig::from_json(json{{"search", {{"distance_threshold", 1.5}}}}, "."); });
  EXPECT_NE(e.find("'search.distance_threshold' = 1.5 is out of range"), std::string::npos) << e;
  EXPECT_NE(error_of([] { HopConfig::from_json(json{{"search", {{"particles", 0}}}}, "."); })
                .find("'search.particles'"),
            std::string::npos);
  EXPECT_NE(error_of([] { HopConfig::from_json(json{{"search", {{"refine", "cubic"}}}}, "."); })
                .find("not one of: none, subpixel"),
            std::string::npos);
  EXPECT_NE(error_of([] { HopConfig::from_json(json{{"preset", "fast"}}, "."); }).find("'preset'"),
            std::string::npos);
}

TEST(Config, InvalidHogLayoutIsRejected) {
  // The paper's own 180 px crop with 64/32 blocks: not an OpenCV HOG window.
  const std::string e = error_of([] {
    HopConfig::from_json(json{{"preset", "paper"}, {"hog", {{"window", 180}}}}, ".");
  });
  EXPECT_NE(e.find("multiple of stride"), std::string::npos) << e;
  EXPECT_NE(e.find("'hog"), std::string::npos) << e;
}

TEST(Config, NodataAcceptsNullAndNumbers) {
  EXPECT_FALSE(HopConfig::from_json(json{{"map", {{"nodata", nullptr}}}}, ".").map.nodata.has_value());
  EXPECT_EQ(*HopConfig::from_json(json{{"map", {{"nodata", 7}}}}, ".").map.nodata, 7.0);
}

TEST(Config, RelativeRastersResolveAgainstTheConfigFolder) {
  const HopConfig c = HopConfig::from_json(json{{"map", {{"rasters", {"maps/a.tif", "/abs/b.tif"}}}}},
                                           "/some/config");
  EXPECT_EQ(c.map.rasters[0], "/some/config/maps/a.tif");
  EXPECT_EQ(c.map.rasters[1], "/abs/b.tif");
}

TEST(Config, MalformedFileIsAnErrorNamingTheFile) {
  const auto file = std::filesystem::temp_directory_path() / "hopnav_bad_config.json";
  std::ofstream(file) << "{ \"search\": { \"particles\": 50, } }";
  const std::string e = error_of([&] { HopConfig::load(file.string()); });
  EXPECT_NE(e.find(file.string()), std::string::npos) << e;
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;
  EXPECT_NE(error_of([] { HopConfig::load("/nonexistent/hop.json"); }).find("cannot open"), std::string::npos);
  // A number no double holds is invalid JSON too, not an escaping exception
  // (fuzz_dataset found it in a dataset's meta.json).
  std::ofstream(file, std::ios::trunc) << "{ \"search\": { \"particles\": 3922.221920E929126 } }";
  const std::string overflow = error_of([&] { HopConfig::load(file.string()); });
  EXPECT_NE(overflow.find("not valid JSON"), std::string::npos) << overflow;
}

TEST(Config, TrackerKeysAreReadEchoedAndBounded) {
  const HopConfig c = HopConfig::from_json(
      json{{"localizer",
            {{"tracker", {{"track_scale", 1.0}, {"lk_window_px", 21}, {"lk_levels", 4}, {"lk_backward_levels", 2},
                           {"forward_backward", false}}}}}},
      ".");
  EXPECT_EQ(c.localizer.tracker.track_scale, 1.0);
  EXPECT_EQ(c.localizer.tracker.lk_window_px, 21);
  EXPECT_EQ(c.localizer.tracker.lk_levels, 4);
  EXPECT_EQ(c.localizer.tracker.lk_backward_levels, 2);
  EXPECT_EQ(c.to_json()["localizer"]["tracker"]["lk_backward_levels"], 2);
  EXPECT_FALSE(c.localizer.tracker.forward_backward);
  EXPECT_EQ(c.to_json()["localizer"]["tracker"]["lk_window_px"], 21);
  EXPECT_EQ(HopConfig::from_preset("hopnav").localizer.tracker.track_scale, 0.5);
  EXPECT_NE(error_of([] { HopConfig::from_json(json{{"localizer", {{"tracker", {{"track_scale", 0.05}}}}}}, "."); })
                .find("'localizer.tracker.track_scale'"),
            std::string::npos);
  EXPECT_NE(error_of([] { HopConfig::from_json(json{{"localizer", {{"tracker", {{"lk_window_px", 2}}}}}}, "."); })
                .find("'localizer.tracker.lk_window_px'"),
            std::string::npos);
}

TEST(Config, MapFileAndAreaAreReadAndPathsAreRelativeToTheConfig) {
  const HopConfig c = HopConfig::from_json(json{{"map", {{"file", "maps/city.hopmap"}, {"area", "60.4,22.4,60.5,22.5"}}}},
                                           "/etc/hopnav");
  EXPECT_EQ(c.map.file, "/etc/hopnav/maps/city.hopmap");
  ASSERT_TRUE(c.map.area.has_value());
  EXPECT_DOUBLE_EQ(c.map.area->north, 60.5);
  EXPECT_EQ(c.to_json()["map"]["area"], "60.4,22.4,60.5,22.5");
  EXPECT_NE(error_of([] { HopConfig::from_json(json{{"map", {{"area", "60.5,22.4,60.4,22.5"}}}}, "."); })
                .find("is empty or off the globe"),
            std::string::npos);
}
