#include <gtest/gtest.h>

#include <cmath>

#include "hopnav/core/error.hpp"
#include "hopnav/eval/crop_trials.hpp"
#include "hopnav/features/window_descriptor.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/search/global_search.hpp"
#include "hopnav/search/particle_search.hpp"
#include "hopnav/search/registrar.hpp"
#include "support/demo_maps.hpp"
#include "support/test_data.hpp"

namespace {

struct DemoMaps {
  const hopnav::Map& map;
  const hopnav::Map& world;
};

DemoMaps demo() { return {hopnav::test::demo_map(), hopnav::test::demo_world()}; }

hopnav::HopConfig preset(const std::string& name) { return hopnav::HopConfig::from_preset(name); }

hopnav::CropTrialOptions trials(int count, unsigned seed = 1) {
  hopnav::CropTrialOptions o;
  o.count = count;
  o.seed = seed;
  o.max_shift_px = 15.0;
  return o;
}

hopnav::FrameDescriptor descriptor_at(const hopnav::Map& m, cv::Point tl, const hopnav::HogOptions& o) {
  return hopnav::FrameDescriptor(hopnav::compute_window_descriptor(m.grey(), tl, o));
}

}  // namespace

TEST(ParticleSearch, SameImageCropsWithinThreePixelsWithPaperParameters) {
  hopnav::Registrar r(demo().map, preset("paper"));
  const auto t = hopnav::run_crop_trials(demo().map, demo().map, r, trials(150), false);
  ASSERT_EQ(t.size(), 150u);
  // Delta_c = 4 px and 50 of the 121 grid nodes: the nearest drawn node is
  // often 3-4 px away, and sigma = 0.01 collapses the mean onto it.
  // Measured on the demo map: 64 % within 3 px, 95 % within 6 px.
  EXPECT_GE(hopnav::fraction_within(t, 3.0, true), 0.60);
  EXPECT_GE(hopnav::fraction_within(t, 6.0, true), 0.92);
}

TEST(ParticleSearch, SubpixelRefinementFindsSameImageCropsWithinOnePixel) {
  hopnav::HopConfig c = preset("paper");
  c.search.refine = "subpixel";
  hopnav::Registrar r(demo().map, c);
  const auto t = hopnav::run_crop_trials(demo().map, demo().map, r, trials(150, 2), false);
  EXPECT_GE(hopnav::fraction_within(t, 1.0, true), 0.99);
  EXPECT_LT(hopnav::median_error_px(t), 0.1);
}

TEST(ParticleSearch, SecondDateCropsAreRegistered) {
  hopnav::Registrar r(demo().map, preset("hopnav"));
  const auto t = hopnav::run_crop_trials(demo().map, demo().world, r, trials(100, 3), false);
  // The dates differ by a ~2 px georeference shift (data/demo/README.md), so
  // "correct" is within 4 px here.
  EXPECT_GE(hopnav::fraction_within(t, 4.0, true), 0.90);
}

TEST(ParticleSearch, CoarseDecidesWhenItsMinimumPassesTau) {
  hopnav::ParticleSearchOptions o;
  o.distance_threshold = 1.0;
  const hopnav::HogOptions hog;
  hopnav::HogTileCache table(demo().map.grey(), hog, {});
  hopnav::ParticleSearch search(table, o);
  const auto r = search.search(descriptor_at(demo().map, {300, 300}, hog), {305, 297});
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.level, hopnav::SearchLevel::coarse);
  EXPECT_EQ(r.evaluated, 50);  // N particles, the fine level never ran
  EXPECT_EQ(r.fine_md, 1.0);
}

TEST(ParticleSearch, OutlierKeepsThePredictionAfterBothLevels) {
  hopnav::ParticleSearchOptions o;
  o.distance_threshold = 0.0;  // nothing passes
  const hopnav::HogOptions hog;
  hopnav::HogTileCache table(demo().map.grey(), hog, {});
  hopnav::ParticleSearch search(table, o);
  const cv::Point2d predicted(305.3, 297.8);
  // A second-date frame: no window matches it exactly (d > 0 everywhere).
  const auto r = search.search(descriptor_at(demo().world, {300, 300}, hog), predicted);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.level, hopnav::SearchLevel::fine);
  EXPECT_EQ(r.top_left, predicted);
  EXPECT_EQ(r.evaluated, 50 + 21 * 21);
  EXPECT_GT(r.fine_md, 0.0);
  EXPECT_LT(r.fine_md, 0.75);  // the true place is in the fine square
}

TEST(ParticleSearch, FineLevelRescuesAFailedCoarseLevel) {
  const hopnav::HogOptions hog;
  hopnav::HogTileCache table(demo().map.grey(), hog, {});
  const auto frame = descriptor_at(demo().map, {300, 300}, hog);
  const cv::Point2d predicted(302, 301);  // truth 2-1 px off: between coarse nodes, on the fine grid
  hopnav::ParticleSearchOptions o;
  o.distance_threshold = 0.0;
  const auto probe = hopnav::ParticleSearch(table, o).search(frame, predicted);
  ASSERT_LT(probe.fine_md, probe.coarse_md);
  o.distance_threshold = (probe.fine_md + probe.coarse_md) / 2.0;
  const auto r = hopnav::ParticleSearch(table, o).search(frame, predicted);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.level, hopnav::SearchLevel::fine);
  EXPECT_LT(cv::norm(r.top_left - cv::Point2d(300, 300)), 1.0);
}

TEST(ParticleSearch, SameSeedSameResult) {
  const hopnav::HogOptions hog;
  hopnav::HogTileCache table(demo().map.grey(), hog, {});
  hopnav::ParticleSearch a(table, {}), b(table, {});
  for (int i = 0; i < 5; ++i) {
    const auto frame = descriptor_at(demo().world, {200 + 40 * i, 250}, hog);
    const auto ra = a.search(frame, {207.0 + 40 * i, 244.0});
    const auto rb = b.search(frame, {207.0 + 40 * i, 244.0});
    EXPECT_EQ(ra.top_left, rb.top_left);
    EXPECT_EQ(ra.md, rb.md);
  }
}

TEST(ParticleSearch, NoiseFrameIsAnOutlier) {
  cv::Mat noise(210, 210, CV_8UC1);
  cv::RNG(4).fill(noise, cv::RNG::UNIFORM, 0, 256);
  hopnav::Registrar r(demo().map, preset("paper"));
  const auto reg = r.locate_near(noise, {400, 400});
  EXPECT_FALSE(reg.fixed);
  EXPECT_EQ(reg.centre, cv::Point2d(400, 400));
  EXPECT_GT(reg.md, 0.75);
}

TEST(ParticleSearch, EdgesAndBadPredictionsAreSafe) {
  const hopnav::HogOptions hog;
  hopnav::HogTileCache table(demo().map.grey(), hog, {});
  hopnav::ParticleSearch search(table, {});
  const auto frame = descriptor_at(demo().map, {0, 0}, hog);
  const auto edge = search.search(frame, {2, 3});  // half the square is off the map
  EXPECT_TRUE(edge.accepted);
  EXPECT_LT(cv::norm(edge.top_left), 4.0);
  const auto off = search.search(frame, {-5000, 10});  // nothing of the square is on the map
  EXPECT_FALSE(off.accepted);
  EXPECT_EQ(off.evaluated, 0);
  EXPECT_THROW(search.search(frame, {NAN, 10}), hopnav::Error);
  EXPECT_THROW(search.search(hopnav::FrameDescriptor(std::vector<float>(7, 1.0f)), {10, 10}),
               hopnav::Error);
}

TEST(GlobalSearch, FindsSameImageCropsExactly) {
  hopnav::Registrar r(demo().map, preset("hopnav"));
  const auto t = hopnav::run_crop_trials(demo().map, demo().map, r, trials(8, 5), true);
  ASSERT_EQ(t.size(), 8u);
  for (const auto& trial : t) {
    EXPECT_LT(trial.error_px, 0.5);
    EXPECT_EQ(trial.result.level, hopnav::SearchLevel::global);
    EXPECT_TRUE(trial.result.fixed);
    EXPECT_GT(trial.result.psr, 10.0);
  }
}

TEST(GlobalSearch, FindsSecondDateCrops) {
  hopnav::Registrar r(demo().map, preset("hopnav"));
  const auto t = hopnav::run_crop_trials(demo().map, demo().world, r, trials(20, 6), true);
  EXPECT_GE(hopnav::fraction_within(t, 4.0, false), 0.95);
}

TEST(GlobalSearch, ConfidenceMapAndInputChecks) {
  hopnav::GlobalSearch g(demo().map.grey(), demo().map.valid(), {});
  const cv::Mat frame = demo().map.grey()(cv::Rect(300, 200, 192, 192));
  const hopnav::GlobalResult res = g.locate(frame);
  ASSERT_TRUE(res.found);
  EXPECT_EQ(res.confidence.cols, demo().map.width() - 191);
  EXPECT_EQ(res.confidence.rows, demo().map.height() - 191);
  EXPECT_GT(res.score, 0.95);  // < 1: the frame is smoothed without its surroundings
  EXPECT_NEAR(res.top_left.x, 300, 0.5);
  EXPECT_NEAR(res.top_left.y, 200, 0.5);
  // Windows reaching past the rotated footprint are not searchable.
  EXPECT_EQ(res.confidence.at<float>(0, 0), -1.0f);
  EXPECT_THROW(g.locate(cv::Mat(2000, 10, CV_8UC1, cv::Scalar(0))), hopnav::Error);
  EXPECT_THROW(g.locate(cv::Mat(100, 100, CV_32FC1, cv::Scalar(0))), hopnav::Error);
}

class GlobalSignals : public ::testing::TestWithParam<std::string> {};

TEST_P(GlobalSignals, EverySignalFindsASameImageCrop) {
  hopnav::GlobalSearchOptions o;
  o.signal = GetParam();
  hopnav::GlobalSearch g(demo().map.grey(), demo().map.valid(), o);
  const hopnav::GlobalResult res = g.locate(demo().map.grey()(cv::Rect(420, 333, 160, 160)));
  EXPECT_NEAR(res.top_left.x, 420, 0.5);
  EXPECT_NEAR(res.top_left.y, 333, 0.5);
}

INSTANTIATE_TEST_SUITE_P(All, GlobalSignals,
                         ::testing::Values("grey", "gradient", "orientation", "orientation2"));

TEST(Registrar, RejectsFramesItCannotUse) {
  hopnav::Registrar r(demo().map, preset("paper"));
  EXPECT_THROW(r.locate_near(cv::Mat(100, 300, CV_8UC1, cv::Scalar(0)), {300, 300}), hopnav::Error);
  EXPECT_THROW(r.locate_near(cv::Mat(300, 300, CV_8UC3, cv::Scalar(0)), {300, 300}), hopnav::Error);
  EXPECT_THROW(r.locate_global(cv::Mat()), hopnav::Error);
}
