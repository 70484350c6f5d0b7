#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "hopnav/core/error.hpp"
#include "hopnav/features/descriptor_distance.hpp"
#include "hopnav/features/hog_lookup.hpp"
#include "hopnav/features/window_descriptor.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "support/test_data.hpp"

namespace {

const cv::Mat& demo_grey() {
  static const cv::Mat grey = [] {
    hopnav::MapOptions o;
    o.rasters = {hopnav::test::demo_map_raster()};
    o.nodata = 0.0;
    return hopnav::build_map(o).grey().clone();
  }();
  return grey;
}

hopnav::HogOptions layout(int cell, int window) {
  hopnav::HogOptions o;
  o.cell = cell;
  o.block = 2 * cell;
  o.stride = cell;
  o.window = window;
  return o;
}

// Largest difference between `descriptor_at`'s descriptors and OpenCV's own
// of the same windows of `grey`, for window top-lefts from `first` to `last`
// (inclusive): the four extreme ones and `random` others.
template <typename Descriptor>
double worst_difference_from_opencv(const hopnav::HogOptions& o, const cv::Mat& grey, cv::Point first, cv::Point last,
                                    int random, unsigned seed, const Descriptor& descriptor_at) {
  const cv::HOGDescriptor hog = o.make_descriptor();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> px(first.x, last.x), py(first.y, last.y);
  std::vector<cv::Point> offsets = {first, {last.x, first.y}, {first.x, last.y}, last};
  for (int i = 0; i < random; ++i) offsets.emplace_back(px(rng), py(rng));
  double worst = 0.0;
  for (const auto& p : offsets) {
    std::vector<float> expected;
    hog.compute(grey(cv::Rect(p, cv::Size(o.window, o.window))), expected);
    const std::vector<float> got = descriptor_at(p);
    EXPECT_EQ(got.size(), expected.size());
    for (size_t i = 0; i < got.size() && i < expected.size(); ++i) {
      worst = std::max(worst, static_cast<double>(std::abs(got[i] - expected[i])));
    }
  }
  return worst;
}

// The table's descriptors, anywhere on it.
double worst_difference(const hopnav::HogLookupTable& table, const cv::Mat& grey, unsigned seed) {
  return worst_difference_from_opencv(table.options(), grey, {table.min_x(), table.min_y()},
                                      {table.max_x(), table.max_y()}, 300, seed,
                                      [&](cv::Point p) { return table.descriptor(p.x, p.y); });
}

// The frame's descriptor is computed by our own accumulation, not by
// cv::HOGDescriptor (for speed); it must still be OpenCV's, at the image's
// corners (border gradients) and anywhere inside, for every layout.
double worst_window_difference(const hopnav::HogOptions& o, const cv::Mat& grey, unsigned seed) {
  const hopnav::WindowDescriptor descriptor(o);  // its tables once, as the registrar holds it
  return worst_difference_from_opencv(o, grey, {0, 0}, {grey.cols - o.window, grey.rows - o.window}, 40, seed,
                                      [&](cv::Point p) { return descriptor.compute(grey, p); });
}

}  // namespace

class HogLayouts : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(HogLayouts, TableEqualsOpenCvAtRandomOffsetsOfARealMap) {
  const auto [cell, window] = GetParam();
  const hopnav::HogLookupTable table(demo_grey(), layout(cell, window));
  const double worst = worst_difference(table, demo_grey(), 7);
  std::printf("cell %d, window %d: largest difference from OpenCV %.3g\n", cell, window, worst);
  EXPECT_LT(worst, 2e-5);
}

INSTANTIATE_TEST_SUITE_P(PaperAndOurs, HogLayouts,
                         ::testing::Values(std::pair{32, 192}, std::pair{32, 160}, std::pair{16, 192},
                                           std::pair{8, 192}));

TEST(HogTable, GammaCorrectedLayoutAlsoMatches) {
  hopnav::HogOptions o = layout(32, 192);
  o.gamma_correction = true;
  const hopnav::HogLookupTable table(demo_grey(), o);
  EXPECT_LT(worst_difference(table, demo_grey(), 11), 2e-5);
}

TEST(HogTable, AreaTableHoldsTheSameValuesAsTheWholeMap) {
  const hopnav::HogOptions o = layout(32, 192);
  const cv::Rect area(200, 150, 300, 260);
  const hopnav::HogLookupTable part(demo_grey(), o, area);
  EXPECT_EQ(part.min_x(), 200);
  EXPECT_EQ(part.max_x(), 200 + 300 - 192);
  EXPECT_FALSE(part.contains_window(199, 150));
  EXPECT_LT(worst_difference(part, demo_grey(), 3), 2e-5);
}

TEST(HogTable, ReportsItsMemory) {
  const hopnav::HogOptions o = layout(32, 192);
  const hopnav::HogLookupTable table(demo_grey(), o);
  const size_t positions = static_cast<size_t>(demo_grey().cols - 63) * (demo_grey().rows - 63);
  EXPECT_EQ(table.memory_bytes(), positions * (36 + 2) * sizeof(float));
  EXPECT_GT(table.build_seconds(), 0.0);
}

TEST(HogTable, RejectsWindowsOffTheMapAndBadInput) {
  const hopnav::HogLookupTable table(demo_grey(), layout(32, 192));
  EXPECT_THROW(table.descriptor(table.max_x() + 1, 0), hopnav::Error);
  EXPECT_THROW(table.descriptor(-1, 0), hopnav::Error);
  EXPECT_THROW(hopnav::HogLookupTable(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), layout(32, 192)),
               hopnav::Error);
  EXPECT_THROW(hopnav::HogLookupTable(cv::Mat(300, 300, CV_32FC1, cv::Scalar(0)), layout(32, 192)),
               hopnav::Error);
  EXPECT_THROW(hopnav::compute_window_descriptor(demo_grey(), {demo_grey().cols - 100, 0}, layout(32, 192)),
               hopnav::Error);
}

TEST_P(HogLayouts, FrameWindowDescriptorEqualsOpenCv) {
  const auto [cell, window] = GetParam();
  const double worst = worst_window_difference(layout(cell, window), demo_grey(), 13);
  std::printf("cell %d, window %d: frame descriptor's largest difference from OpenCV %.3g\n", cell, window, worst);
  EXPECT_LT(worst, 2e-5);
}

TEST(HogWindowDescriptor, MatchesOpenCvWithGammaAndAStrideOfTwoCells) {
  hopnav::HogOptions gamma = layout(32, 192);
  gamma.gamma_correction = true;
  EXPECT_LT(worst_window_difference(gamma, demo_grey(), 17), 2e-5);
  hopnav::HogOptions wide = layout(16, 192);
  wide.block = 64;  // four cells a side, blocks overlapping by two
  wide.stride = 32;
  EXPECT_LT(worst_window_difference(wide, demo_grey(), 19), 2e-5);
  // A window-sized image: no pixels around it at all.
  const cv::Mat exact = demo_grey()(cv::Rect(250, 200, 192, 192)).clone();
  EXPECT_LT(worst_window_difference(layout(32, 192), exact, 23), 2e-5);
}

TEST(HogWindowDescriptor, RejectsBadInput) {
  const hopnav::HogOptions o = layout(32, 192);
  EXPECT_THROW(hopnav::compute_window_descriptor(demo_grey(), {-1, 0}, o), hopnav::Error);
  EXPECT_THROW(hopnav::compute_window_descriptor(cv::Mat(191, 300, CV_8UC1, cv::Scalar(9)), {0, 0}, o),
               hopnav::Error);
  EXPECT_THROW(hopnav::compute_window_descriptor(cv::Mat(300, 300, CV_32FC1, cv::Scalar(0)), {0, 0}, o),
               hopnav::Error);
  hopnav::HogOptions bad = o;
  bad.stride = 48;  // (window - block) not a multiple of it
  EXPECT_THROW(hopnav::compute_window_descriptor(demo_grey(), {0, 0}, bad), hopnav::Error);
}

TEST(HogDistance, IsZeroForTheSameWindowAndBounded) {
  const hopnav::HogOptions o = layout(32, 192);
  const hopnav::HogLookupTable table(demo_grey(), o);
  const hopnav::FrameDescriptor here(hopnav::compute_window_descriptor(demo_grey(), {300, 250}, o));
  EXPECT_LT(hopnav::hog_distance_at(table, 300, 250, here), 1e-5);
  EXPECT_GT(hopnav::hog_distance_at(table, 304, 250, here), 0.01);  // one grid step away
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> p(0, table.max_x());
  double far_sum = 0;
  for (int i = 0; i < 100; ++i) {
    const double d = hopnav::hog_distance_at(table, p(rng), p(rng) % (table.max_y() + 1), here);
    EXPECT_GE(d, 0.0);
    EXPECT_LE(d, 1.0);
    far_sum += d;
  }
  // Unrelated places mostly fail tau_d = 0.75 (a correlation below 0.25).
  EXPECT_GT(far_sum / 100, 0.75);
}

TEST(HogDistance, VectorFormAgreesWithTheTable) {
  const hopnav::HogOptions o = layout(16, 192);
  const hopnav::HogLookupTable table(demo_grey(), o);
  const hopnav::FrameDescriptor a(table.descriptor(100, 120));
  const hopnav::FrameDescriptor b(table.descriptor(400, 300));
  EXPECT_NEAR(hopnav::hog_distance(a, b), hopnav::hog_distance_at(table, 100, 120, b), 1e-5);
  EXPECT_NEAR(hopnav::hog_distance(a, a), 0.0, 1e-5);  // float sums
}

TEST(HogDistance, FlatFrameMatchesNothingAndLayoutsMustAgree) {
  const hopnav::HogOptions o = layout(32, 192);
  const hopnav::HogLookupTable table(demo_grey(), o);
  const cv::Mat flat(192, 192, CV_8UC1, cv::Scalar(128));
  const hopnav::FrameDescriptor f(hopnav::compute_window_descriptor(flat, {0, 0}, o));
  EXPECT_EQ(hopnav::hog_distance_at(table, 10, 10, f), 1.0);
  const hopnav::FrameDescriptor small(std::vector<float>(10, 0.5f));
  EXPECT_THROW(hopnav::hog_distance_at(table, 10, 10, small), hopnav::Error);
  EXPECT_THROW(hopnav::hog_distance(f, small), hopnav::Error);
}
