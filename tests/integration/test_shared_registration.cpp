// Registration on real imagery: single source (the frame is a crop of the
// map's own image) and two dates (LEVIR-CD A as map, B as frames). The floors
// asserted here were measured with hop-bench-accuracy (README, "Accuracy").
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "hopnav/eval/crop_trials.hpp"
#include "hopnav/features/cfog.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/localizer/global_searcher.hpp"
#include "hopnav/localizer/matcher.hpp"
#include "hopnav/search/global_search.hpp"
#include "support/test_data.hpp"

using hopnav::test::shared_path;

namespace {

hopnav::Map load(const std::vector<std::string>& rasters, double px_per_m) {
  hopnav::MapOptions o;
  for (const auto& r : rasters) o.rasters.push_back(shared_path(r));
  o.px_per_m = px_per_m;
  return hopnav::build_map(o);
}

hopnav::Map load_on(const hopnav::Map& map, const std::vector<std::string>& rasters) {
  hopnav::MapOptions o;
  for (const auto& r : rasters) o.rasters.push_back(shared_path(r));
  return hopnav::build_map_on_grid(o, map.grid());
}

hopnav::CropTrialOptions crops(int count, unsigned seed, double min_texture = 0.0) {
  hopnav::CropTrialOptions o;
  o.count = count;
  o.seed = seed;
  o.max_shift_px = 15.0;
  o.min_texture = min_texture;
  return o;
}

hopnav::HopConfig config(const std::string& preset, int window, const std::string& refine) {
  hopnav::HopConfig c = hopnav::HopConfig::from_preset(preset);
  c.hog.window = window;
  c.search.refine = refine;
  return c;
}

// Measured on LEVIR's two dates by the tests below (values printed there),
// the 192-px window matched on the map halved once (1 m px).
constexpr double kCfogFloorWithin3px = 0.42;       // measured 50 %
constexpr double kCfogFloorFixedWithin3px = 0.38;  // measured 46 %
constexpr int kCfogMostWrongAccepted = 3;          // of 100; measured 1

// The CFOG matcher as the hopnav preset configures it, on the registrar's
// map, window and search square; `min_matched_window_px` 0 matches at the
// map's own resolution.
std::unique_ptr<hopnav::Matcher> cfog_matcher(const hopnav::Map& map, hopnav::Registrar& registrar,
                                              int min_matched_window_px = -1) {
  hopnav::HopConfig c = hopnav::HopConfig::from_preset("hopnav");
  c.localizer.matcher = "cfog";
  if (min_matched_window_px >= 0) c.localizer.cfog.min_matched_window_px = min_matched_window_px;
  return hopnav::make_matcher(map, c, c.localizer, registrar);
}

// Crops whose mean gradient is below this are blank fields (README, "Accuracy").
constexpr double kTextured = 4.0;

struct SingleSource {
  const char* name;
  std::vector<std::string> rasters;
  double px_per_m;
};

const std::vector<SingleSource>& single_sources() {
  static const std::vector<SingleSource> sets = {
      {"turku", {"turku/sat_map_02.png", "turku/sat_map_03.png", "turku/sat_map_04.png"}, 3.15},
      {"levir A", {"levir-buda/A/test_1.png"}, 2.0},
  };
  return sets;
}

}  // namespace

class SingleSourceWindows : public ::testing::TestWithParam<int> {};

TEST_P(SingleSourceWindows, PaperParametersFindCropsWithinThreePixels) {
  HOPNAV_REQUIRE_SHARED_DATA();
  for (const auto& set : single_sources()) {
    const hopnav::Map map = load(set.rasters, set.px_per_m);
    hopnav::Registrar paper(map, config("paper", GetParam(), "none"));
    const auto t = hopnav::run_crop_trials(map, map, paper, crops(150, 11, kTextured), false);
    ASSERT_EQ(t.size(), 150u) << set.name;
    const double within3 = hopnav::fraction_within(t, 3.0, true);
    std::printf("%s, window %d, paper: %.1f %% within 3 px, %.1f %% within 6 px\n", set.name, GetParam(),
                100 * within3, 100 * hopnav::fraction_within(t, 6.0, true));
    // The paper's Delta_c = 4 grid with 50 of its 121 nodes drawn: the best
    // drawn node is up to ~6 px from the truth and sigma = 0.01 keeps it.
    EXPECT_GE(within3, 0.55) << set.name;  // measured 64-71 %
    EXPECT_GE(hopnav::fraction_within(t, 6.0, true), 0.87) << set.name;  // measured 90-97 %
  }
}

TEST_P(SingleSourceWindows, SubpixelRefinementFindsTexturedCropsWithinOnePixel) {
  HOPNAV_REQUIRE_SHARED_DATA();
  for (const auto& set : single_sources()) {
    const hopnav::Map map = load(set.rasters, set.px_per_m);
    hopnav::Registrar refined(map, config("paper", GetParam(), "subpixel"));
    const auto t = hopnav::run_crop_trials(map, map, refined, crops(150, 12, kTextured), false);
    EXPECT_GE(hopnav::fraction_within(t, 1.0, true), 0.99) << set.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Windows160And192, SingleSourceWindows, ::testing::Values(160, 192));

class TwoDates : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!hopnav::test::shared_data_available()) return;
    map_ = std::make_unique<hopnav::Map>(load({"levir-buda/A/test_1.png", "levir-buda/A/test_2.png"}, 2.0));
    world_ = std::make_unique<hopnav::Map>(load_on(*map_, {"levir-buda/B/test_1.png", "levir-buda/B/test_2.png"}));
  }
  static void TearDownTestSuite() { map_.reset(), world_.reset(); }
  static std::unique_ptr<hopnav::Map> map_, world_;
};
std::unique_ptr<hopnav::Map> TwoDates::map_, TwoDates::world_;

TEST_F(TwoDates, LocalSearchSuccessRate) {
  HOPNAV_REQUIRE_SHARED_DATA();
  struct Case {
    const char* preset;
    double floor_within_3px;   // measured: paper 9 %, hopnav 21 % (100 crops, seed 21)
    double floor_within_10px;  // measured: paper 42 %, hopnav 38 % (more rejected by tau_d)
  };
  for (const Case c : {Case{"paper", 0.06, 0.35}, Case{"hopnav", 0.16, 0.30}}) {
    hopnav::Registrar r(*map_, hopnav::HopConfig::from_preset(c.preset));
    const auto t = hopnav::run_crop_trials(*map_, *world_, r, crops(100, 21), false);
    const double ok3 = hopnav::fraction_within(t, 3.0, true), ok10 = hopnav::fraction_within(t, 10.0, true);
    std::printf("levir two dates, %s: fixed and within 3 px %.1f %%, within 10 px %.1f %%, median %.2f px\n",
                c.preset, 100 * ok3, 100 * ok10, hopnav::median_error_px(t));
    EXPECT_GE(ok3, c.floor_within_3px) << c.preset;
    EXPECT_GE(ok10, c.floor_within_10px) << c.preset;
  }
}

// The CFOG matcher (the default's) on the same second-date crops as HOG
// above, with the same 192-px window and search square. Measured (100 crops,
// seed 21): the best place within 3 px of the georeference for 50 % of the
// crops against HOG's 21 %, and within 3 px with its own test passed 46 %
// against 21 % (LEVIR's two dates are themselves displaced by 1-9 px).
TEST_F(TwoDates, CfogFindsSecondDateCropsFarMoreOftenThanHog) {
  HOPNAV_REQUIRE_SHARED_DATA();
  hopnav::Registrar r(*map_, hopnav::HopConfig::from_preset("hopnav"));
  const auto cfog = cfog_matcher(*map_, r);
  const auto by_cfog = hopnav::run_crop_trials(*map_, *world_, r, crops(100, 21), hopnav::locate_by(*cfog));
  const auto by_hog = hopnav::run_crop_trials(*map_, *world_, r, crops(100, 21), false);
  for (double px : {1.5, 3.0, 5.0, 10.0}) {
    std::printf("levir two dates, within %.1f px: cfog %.0f %% (fixed %.0f %%), hog %.0f %% (fixed %.0f %%)\n", px,
                100 * hopnav::fraction_within(by_cfog, px, false), 100 * hopnav::fraction_within(by_cfog, px, true),
                100 * hopnav::fraction_within(by_hog, px, false), 100 * hopnav::fraction_within(by_hog, px, true));
  }
  const double cfog3 = hopnav::fraction_within(by_cfog, 3.0, false);
  const double cfog3_fixed = hopnav::fraction_within(by_cfog, 3.0, true);
  EXPECT_GE(cfog3, kCfogFloorWithin3px);
  EXPECT_GE(cfog3, 1.5 * hopnav::fraction_within(by_hog, 3.0, false));
  EXPECT_GE(cfog3_fixed, kCfogFloorFixedWithin3px);
  EXPECT_GE(cfog3_fixed, hopnav::fraction_within(by_hog, 3.0, true));
  EXPECT_LT(hopnav::median_error_px(by_cfog), 0.6 * hopnav::median_error_px(by_hog));
}

// What the dates share is coarser than a 0.5 m pixel (fields, roads, the
// woodland's edges; single crowns, shadows and cars change): the same 96 m
// window matched on the map halved once (96 px at 1 m) finds more crops,
// and more that pass its own test, than at the map's own 0.5 m. Measured
// (100 crops, seed 21): within 3 px 50 % against 41 %, fixed and within
// 3 px 46 % against 27 %.
TEST_F(TwoDates, CfogOnTheHalvedMapFindsMoreSecondDateCropsThanAtTheMapsOwnResolution) {
  HOPNAV_REQUIRE_SHARED_DATA();
  const hopnav::HopConfig c = hopnav::HopConfig::from_preset("hopnav");
  ASSERT_EQ(c.hog.window, 192);
  ASSERT_EQ(hopnav::cfog_halvings(c.hog.window, map_->px_per_m(), c.localizer.cfog), 1);
  hopnav::Registrar r(*map_, c);
  const auto halved = cfog_matcher(*map_, r);
  const auto own = cfog_matcher(*map_, r, 0);
  const auto on_halved = hopnav::run_crop_trials(*map_, *world_, r, crops(100, 21), hopnav::locate_by(*halved));
  const auto on_own = hopnav::run_crop_trials(*map_, *world_, r, crops(100, 21), hopnav::locate_by(*own));
  for (double px : {1.5, 3.0, 5.0}) {
    std::printf("levir two dates, within %.1f px: halved %.0f %% (fixed %.0f %%), own resolution %.0f %% (fixed %.0f %%)\n",
                px, 100 * hopnav::fraction_within(on_halved, px, false), 100 * hopnav::fraction_within(on_halved, px, true),
                100 * hopnav::fraction_within(on_own, px, false), 100 * hopnav::fraction_within(on_own, px, true));
  }
  EXPECT_GE(hopnav::fraction_within(on_halved, 3.0, false), hopnav::fraction_within(on_own, 3.0, false) + 0.05);
  EXPECT_GE(hopnav::fraction_within(on_halved, 3.0, true), hopnav::fraction_within(on_own, 3.0, true) + 0.10);
}

// A prediction 120 px from the truth leaves the right place outside the
// search square: whatever the matcher finds there is wrong, and must fail
// its own test (the wrong fixes the localiser would otherwise accept).
TEST_F(TwoDates, CfogRefusesWrongPlacesOnASecondDatePatch) {
  HOPNAV_REQUIRE_SHARED_DATA();
  hopnav::Registrar r(*map_, hopnav::HopConfig::from_preset("hopnav"));
  const auto cfog = cfog_matcher(*map_, r);
  hopnav::CropTrialOptions o = crops(100, 22);
  o.wrong_offset_px = 120.0;
  const auto trials = hopnav::run_crop_trials(*map_, *world_, r, o, hopnav::locate_by(*cfog));
  int accepted = 0;
  for (const auto& t : trials) accepted += t.result.fixed;
  std::printf("levir two dates, searches that cannot hold the truth: %d of %zu accepted\n", accepted, trials.size());
  EXPECT_LE(accepted, kCfogMostWrongAccepted);
}

TEST_F(TwoDates, MinimumDistanceSeparatesRightFromWrongBetterThanPsr) {
  HOPNAV_REQUIRE_SHARED_DATA();
  for (const char* preset : {"paper", "hopnav"}) {
    hopnav::Registrar r(*map_, hopnav::HopConfig::from_preset(preset));
    const auto right = hopnav::run_crop_trials(*map_, *world_, r, crops(100, 31), false);
    hopnav::CropTrialOptions far = crops(100, 32);
    far.wrong_offset_px = 120.0;  // the true place is outside every search square
    const auto wrong = hopnav::run_crop_trials(*map_, *world_, r, far, false);
    std::vector<double> md_right, md_wrong, psr_right, psr_wrong;
    for (const auto& t : right) md_right.push_back(t.result.md), psr_right.push_back(-t.result.psr);
    for (const auto& t : wrong) md_wrong.push_back(t.result.md), psr_wrong.push_back(-t.result.psr);
    const double md_auc = hopnav::auc_lower_is_positive(md_right, md_wrong);
    const double psr_auc = hopnav::auc_lower_is_positive(psr_right, psr_wrong);
    std::printf("levir two dates, %s: AUC of MD %.3f, of PSR %.3f\n", preset, md_auc, psr_auc);
    EXPECT_GE(md_auc, 0.70) << preset;  // measured 0.75 (paper), 0.79 (hopnav)
    EXPECT_GT(md_auc, psr_auc + 0.1) << preset;  // as the paper found: MD, not PSR
  }
}

TEST_F(TwoDates, GlobalSearchFindsSecondDateCropsOnTheJoinedMap) {
  HOPNAV_REQUIRE_SHARED_DATA();
  ASSERT_GE(map_->width(), 2048);
  hopnav::Registrar r(*map_, hopnav::HopConfig::from_preset("hopnav"));
  const auto t = hopnav::run_crop_trials(*map_, *world_, r, crops(40, 41), true);
  double ms = 0;
  for (const auto& trial : t) ms += trial.ms;
  const double ok3 = hopnav::fraction_within(t, 3.0, false), ok10 = hopnav::fraction_within(t, 10.0, false);
  std::printf("levir two dates, global: within 3 px %.1f %%, within 10 px %.1f %%, %.0f ms/frame\n",
              100 * ok3, 100 * ok10, ms / static_cast<double>(t.size()));
  // Measured 60 % within 3 px, 78 % within 10 px. A and B are displaced
  // against each other by a smooth 1-7 px field (README, "Global search"),
  // which bounds what "within 3 px of the georeference" can reach.
  EXPECT_GE(ok3, 0.45);
  EXPECT_GE(ok10, 0.70);
  EXPECT_LT(ms / static_cast<double>(t.size()), 1000.0);
}

// A global peak is verified on the map's own pixel, and where that refuses
// a place it found, the matched (halved) level's passing match at the same
// place vouches for it. Second-date crops as a frame rectified from 80 m
// shows them (blur and sensor noise), searched over the whole joined map:
// the agreement adds right fixes and no wrong one. Measured (60 crops, seed
// 51): fixed within 6 px of the georeference 25 -> 34 (10 vouched for), wrong
// (beyond 12 px) 0 -> 0.
TEST_F(TwoDates, GlobalPeaksTheMatchedLevelVouchesForAddRightFixesAndNoWrongOne) {
  HOPNAV_REQUIRE_SHARED_DATA();
  hopnav::HopConfig both = hopnav::HopConfig::from_preset("hopnav");
  ASSERT_GT(both.localizer.cfog.global_levels_agree_px, 0.0);
  ASSERT_EQ(hopnav::cfog_halvings(both.hog.window, map_->px_per_m(), both.localizer.cfog), 1);
  hopnav::HopConfig own = both;
  own.localizer.cfog.global_levels_agree_px = 0.0;
  hopnav::Registrar registrar(*map_, both);
  struct Count {
    int right = 0, wrong = 0, vouched = 0, vouched_wrong = 0;
  };
  // The same crops (one seed) searched over the whole map by each searcher,
  // with the same noise (an RNG of the run's own, so that the figures do not
  // depend on the tests run before it).
  const auto run = [&](const hopnav::HopConfig& config) {
    hopnav::GlobalSearcher searcher(*map_, config, {config.hog});
    cv::RNG noise_rng(51);
    std::vector<bool> vouched;
    const auto trials = hopnav::run_crop_trials(
        *map_, *world_, registrar, crops(60, 51), [&](const cv::Mat& frame, cv::Point2d) {
          hopnav::GlobalSearchRequest request;
          cv::GaussianBlur(frame, request.frame.image, cv::Size(), 0.7);
          cv::Mat noise(frame.size(), CV_16S);
          noise_rng.fill(noise, cv::RNG::NORMAL, 0.0, 3.0);
          cv::add(request.frame.image, noise, request.frame.image, cv::noArray(), CV_8U);
          request.frame.covered = cv::Mat(frame.size(), CV_8UC1, cv::Scalar(255));
          const hopnav::GlobalSearchResult r = searcher.search(request);
          vouched.push_back(r.fixed && r.match.by_levels_agreeing);
          hopnav::Registration out;
          out.fixed = r.fixed;
          out.centre = r.position_px;  // the window's centre: the request's offset is 0
          return out;
        });
    Count c;
    for (size_t i = 0; i < trials.size(); ++i) {
      if (!trials[i].result.fixed) continue;
      c.right += trials[i].error_px <= 6.0;
      c.wrong += trials[i].error_px > 12.0;
      c.vouched += vouched[i];
      c.vouched_wrong += vouched[i] && trials[i].error_px > 12.0;
    }
    return c;
  };
  const Count c_own = run(own), c_both = run(both);
  std::printf("levir two dates, global peaks verified: on the own pixel %d right, %d wrong; with the matched level "
              "%d right, %d wrong (vouched for: %d, %d of them wrong)\n",
              c_own.right, c_own.wrong, c_both.right, c_both.wrong, c_both.vouched, c_both.vouched_wrong);
  EXPECT_EQ(c_own.vouched, 0);
  EXPECT_GE(c_both.vouched, 3);
  EXPECT_GE(c_both.right, c_own.right + 3);
  EXPECT_EQ(c_both.vouched_wrong, 0);
  EXPECT_LE(c_both.wrong, c_own.wrong);
}

// How fast is for the benchmark (hop-bench-core); a time limit here failed
// under the sanitizers, which slow everything 3x.
TEST(SharedGlobal, LargestMapIsSearchedExactly) {
  HOPNAV_REQUIRE_SHARED_DATA();
  // The largest raster: Sentinel-2 ref, 2400 x 3200 px at 10 m (~2500 x 3300 on our grid).
  hopnav::MapOptions o;
  o.rasters = {shared_path("sentinel2-pair/geotiff/ref_S2A_20160608T153121_T33UUU_sub.tif")};
  o.nodata = 0.0;
  const hopnav::Map map = hopnav::build_map(o);
  hopnav::GlobalSearch g(map.grey(), map.valid(), hopnav::GlobalSearchOptions{});
  const cv::Point truth(1500, 1800);
  const auto start = std::chrono::steady_clock::now();
  const auto res = g.locate(map.grey()(cv::Rect(truth, cv::Size(192, 192))));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("global search on %d x %d: %.3f s\n", map.width(), map.height(), s);
  EXPECT_LT(cv::norm(res.top_left - cv::Point2d(truth)), 1.0);
}
