// The covariance of fixes: a correlation peak's precision, the localiser's
// covariance algebra, and the consistency statistics hop-eval reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hopnav/eval/evaluator.hpp"
#include "hopnav/features/cfog.hpp"
#include "hopnav/localizer/flow_scale.hpp"
#include "hopnav/localizer/relief_drift.hpp"
#include "hopnav/localizer/uncertainty.hpp"
#include "hopnav/search/peak_covariance.hpp"
#include "support/demo_maps.hpp"

namespace {
constexpr double kWidest = 400.0;  // px^2

// A quadratic surface peak - (x' A x) / 2 sampled around its peak.
hopnav::PeakNeighbourhood quadratic(double peak, const cv::Matx22d& curvature) {
  hopnav::PeakNeighbourhood s;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const cv::Vec2d d(dx, dy);
      s.at(dx, dy) = peak - 0.5 * (d.t() * curvature * d)(0);
    }
  }
  return s;
}
}  // namespace

// (1 - rho) / n times the inverse curvature, exactly, for a quadratic peak,
// rotated and anisotropic.
TEST(PeakCovariance, IsTheMisfitOverTheCurvature) {
  const cv::Matx22d curvature(0.04, 0.01, 0.01, 0.02);
  const double n = 100.0, peak = 0.6;
  const cv::Matx22d c = hopnav::peak_covariance_px2(quadratic(peak, curvature), n, kWidest);
  const cv::Matx22d want = curvature.inv() * ((1.0 - peak) / n);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(c.val[k], want.val[k], 1e-9) << k;
}

// A ridge (an edge along y): y is not fixed, so its variance is the widest.
TEST(PeakCovariance, AnEdgeLeavesItsOwnDirectionOpen) {
  const cv::Matx22d c = hopnav::peak_covariance_px2(quadratic(0.5, cv::Matx22d(0.05, 0, 0, 0)), 50.0, kWidest);
  EXPECT_NEAR(c(1, 1), kWidest, 1e-9);
  EXPECT_NEAR(c(0, 0), 0.5 / 50.0 / 0.05, 1e-9);
  EXPECT_NEAR(c(0, 1), 0.0, 1e-9);
}

TEST(Uncertainty, SigmaMahalanobisAndAxes) {
  const cv::Matx22d c(4.0, 0.0, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(hopnav::horizontal_sigma_m(c), 2.0);
  EXPECT_DOUBLE_EQ(hopnav::squared_mahalanobis({2.0, 1.0}, c), 2.0);
  EXPECT_TRUE(std::isinf(hopnav::squared_mahalanobis({1.0, 0.0}, cv::Matx22d::zeros())));
  const cv::Matx22d en = hopnav::east_north(cv::Matx22d(4.0, 1.0, 1.0, 2.0));
  EXPECT_DOUBLE_EQ(en(0, 1), -1.0);
  EXPECT_DOUBLE_EQ(en(1, 1), 2.0);
}

// adaptive: the measured scatter (at least its floor), the match's shape
// scaled, the map's georeference error; before a scatter is measured, and
// always when fixed: fix_sigma_px. On a 2 px/m map.
TEST(Uncertainty, FixCovarianceFollowsTheModel) {
  hopnav::UncertaintyOptions o;
  o.match_scale = 100.0;
  o.min_fix_sigma_px = 0.5;
  o.attitude_sigma_deg = 0.5;
  hopnav::FixErrorSources s;
  s.scatter_sigma_m = 0.6;
  s.match_px2 = cv::Matx22d(0.02, 0.0, 0.0, 0.08);  // px^2
  s.altitude_m = 80.0;
  s.georeference_sigma_m = 3.0;
  const double attitude = std::pow(80.0 * std::tan(0.5 * M_PI / 180.0), 2);  // 0.49 m^2
  const cv::Matx22d m = hopnav::fix_covariance_m2(s, 2.0, o, 1.0);
  EXPECT_NEAR(m(0, 0), 0.36 + attitude + 100 * 0.02 / 4.0 + 9.0, 1e-12);
  EXPECT_NEAR(m(1, 1), 0.36 + attitude + 100 * 0.08 / 4.0 + 9.0, 1e-12);
  hopnav::FixErrorSources small;
  small.scatter_sigma_m = 0.1;  // below the 0.5-px floor
  EXPECT_NEAR(hopnav::fix_covariance_m2(small, 2.0, o, 1.0)(0, 0), 0.0625, 1e-12);
  s.scatter_sigma_m.reset();    // not measured yet: fix_sigma_px
  EXPECT_NEAR(hopnav::fix_covariance_m2(s, 2.0, o, 1.0)(0, 0), 0.25 + attitude + 100 * 0.02 / 4.0 + 9.0, 1e-12);
  // A score 10 % above the threshold, with the 25 % margin: 60 % of the weak sigma.
  o.weak_score_margin = 0.25;
  o.weak_fix_sigma_px = 5.0;
  s.score_margin = 0.1;
  const double weak = std::pow(0.6 * 5.0 / 2.0, 2);
  EXPECT_NEAR(hopnav::fix_covariance_m2(s, 2.0, o, 1.0)(0, 0), 0.25 + attitude + weak + 100 * 0.02 / 4.0 + 9.0, 1e-12);
  s.score_margin = 0.3;  // beyond the margin: none
  EXPECT_NEAR(hopnav::fix_covariance_m2(s, 2.0, o, 1.0)(0, 0), 0.25 + attitude + 100 * 0.02 / 4.0 + 9.0, 1e-12);
  o.fix_model = "fixed";
  EXPECT_NEAR(hopnav::fix_covariance_m2(s, 2.0, o, 1.0)(1, 1), 0.25 + 9.0, 1e-12);
}

// Fixes scattered by a known sigma around a truth moved by exact steps:
// the innovations give that sigma back, once there are enough of them, over
// the last innovation_window only.
TEST(Uncertainty, FixScatterMeasuresTheFixesSigma) {
  hopnav::UncertaintyOptions o;
  o.innovation_window = 400;
  o.innovation_min = 5;
  hopnav::FixScatter scatter(o);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.5), step_noise(0.0, 0.2);
  cv::Point2d previous(noise(rng), noise(rng));
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d fix(noise(rng), noise(rng));
    scatter.add(fix - previous);
    previous = fix;
  }
  EXPECT_FALSE(scatter.sigma_m());
  scatter.clear();
  for (int k = 0; k < 4000; ++k) {
    const cv::Point2d fix(noise(rng), noise(rng));
    // The flow step's own error is in the innovation too: a little more.
    scatter.add(fix - previous + cv::Point2d(step_noise(rng), step_noise(rng)));
    previous = fix;
  }
  ASSERT_TRUE(scatter.sigma_m());
  EXPECT_NEAR(*scatter.sigma_m(), std::sqrt(1.5 * 1.5 + 0.2 * 0.2 / 2.0), 0.1);
}

// The relief's drift is the RMS of the heights found over the heights the
// frames were rectified at; none found, none; a height it cannot use is
// not counted.
TEST(Uncertainty, ReliefDriftIsTheRmsOfTheHeightsFoundOverTheHeights) {
  hopnav::ReliefDrift relief;
  EXPECT_EQ(relief.fraction(), 0.0);
  relief.add(8.0, 80.0);    // the ground 8 m above what the frames assumed: 10 %
  EXPECT_NEAR(relief.fraction(), 0.10, 1e-12);
  relief.add(-24.0, 60.0);  // 24 m below: 40 %
  EXPECT_NEAR(relief.fraction(), std::sqrt((0.1 * 0.1 + 0.4 * 0.4) / 2.0), 1e-12);
  relief.add(std::nan(""), 80.0);
  relief.add(5.0, 0.0);
  relief.add(5.0, -10.0);
  EXPECT_EQ(relief.found(), 2);
  EXPECT_NEAR(relief.fraction(), std::sqrt((0.1 * 0.1 + 0.4 * 0.4) / 2.0), 1e-12);
}

// A share measured with noise counts its square less the noise's variance,
// so that on flat ground (shares that are the fixes' noise alone) the drift
// stays near nothing, and over relief it is the relief's.
TEST(Uncertainty, AShareMeasuredWithNoiseCountsLessItsNoise) {
  hopnav::ReliefDrift flat;
  const double noise = 0.04 * 0.04;  // two fixes' 1.4 m scatter over 50 m
  for (const double share : {0.04, -0.03, 0.05, -0.04}) flat.add_share(share, noise);
  EXPECT_NEAR(flat.fraction(), std::sqrt(std::max(0.0, (0.0016 + 0.0009 + 0.0025 + 0.0016) / 4.0 - noise)), 1e-12);
  EXPECT_LT(flat.fraction(), 0.01);
  hopnav::ReliefDrift hills;
  for (const double share : {0.20, -0.25, 0.22}) hills.add_share(share, noise);
  EXPECT_NEAR(hills.fraction(), std::sqrt((0.04 + 0.0625 + 0.0484) / 3.0 - noise), 1e-12);
  // The heights found and the flow's shares are one RMS.
  hills.add(8.0, 80.0);
  EXPECT_EQ(hills.found(), 4);
  EXPECT_NEAR(hills.fraction(), std::sqrt((0.04 + 0.0625 + 0.0484 - 3 * noise + 0.01) / 4.0), 1e-12);
  hills.add_share(std::nan(""), noise);
  EXPECT_EQ(hills.found(), 4);
}

// The flow's steps 10 % short of the fixes' displacement (the ground 10 %
// farther below than the frames were taken at): nothing until the flow has
// moved the baseline from the anchor, then the scale, and the next one
// another baseline on; after a reset the next fix is only an anchor.
TEST(Uncertainty, FlowScaleIsTheFixesDisplacementAlongTheFlowsOverTheFlowsOnceTheBaselineIsFlown) {
  hopnav::FlowScale scale(50.0);
  const cv::Point2d heading(0.6, -0.8);  // unit, any direction
  std::vector<hopnav::FlowScale::Measurement> measured;
  for (int k = 0; k <= 12; ++k) {
    const cv::Point2d odometry = heading * (10.0 * k);
    // A fix 1.1 times as far, 0.3 m across the line.
    const cv::Point2d fix = heading * (11.0 * k) + cv::Point2d(0.8, 0.6) * 0.3;
    if (const auto m = scale.on_fix(fix, odometry)) measured.push_back(*m);
  }
  ASSERT_EQ(measured.size(), 2U);  // at 50 m and 100 m of flow from the anchor at 0
  for (const auto& m : measured) {
    EXPECT_NEAR(m.scale, 1.1, 1e-9);
    EXPECT_NEAR(m.flown_m, 50.0, 1e-9);
  }
  scale.reset();
  EXPECT_FALSE(scale.on_fix({500.0, 0.0}, {0.0, 0.0}));
  EXPECT_FALSE(scale.on_fix({540.0, 0.0}, {40.0, 0.0}));
  const auto after = scale.on_fix({560.0, 0.0}, {60.0, 0.0});
  ASSERT_TRUE(after);
  EXPECT_NEAR(after->scale, 1.0, 1e-9);
  hopnav::FlowScale off(0.0);
  EXPECT_FALSE(off.on_fix({0.0, 0.0}, {0.0, 0.0}));
  EXPECT_FALSE(off.on_fix({100.0, 0.0}, {100.0, 0.0}));
}

// A window of vertical stripes is found across them but not along them: its
// covariance is open along the stripes; a window of real imagery (the demo's
// Sentinel-2 map) is held in both directions.
TEST(Uncertainty, CfogCovarianceIsWideAlongAnEdge) {
  const hopnav::CfogOptions o;
  const cv::Mat textured = hopnav::test::demo_map().grey()(cv::Rect(360, 340, 136, 136)).clone();
  cv::Mat stripes(textured.size(), CV_8U);
  for (int x = 0; x < stripes.cols; ++x) stripes.col(x).setTo((x / 16) % 2 ? 200 : 60);  // edges 16 px apart, flat between
  const auto match_of = [&](const cv::Mat& image) {
    const auto cube = hopnav::cfog_cube(image, o);
    std::vector<cv::Mat> window;
    for (const cv::Mat& p : cube) window.push_back(p(cv::Rect(20, 20, 96, 96)).clone());
    return hopnav::cfog_match(cube, window, o);
  };
  const hopnav::CfogMatch t = match_of(textured), s = match_of(stripes);
  ASSERT_TRUE(t.found);
  ASSERT_TRUE(s.found);
  EXPECT_LT(cv::norm(t.top_left - cv::Point2d(20, 20)), 0.5);
  std::printf("textured: var x %.2e y %.2e; stripes: var x %.2e y %.2e px^2\n", t.covariance_px2(0, 0),
              t.covariance_px2(1, 1), s.covariance_px2(0, 0), s.covariance_px2(1, 1));
  EXPECT_GT(s.covariance_px2(1, 1), 100.0 * s.covariance_px2(0, 0));  // along the stripes: open
  EXPECT_LT(t.covariance_px2(1, 1), 0.01 * s.covariance_px2(1, 1));
  EXPECT_GT(t.covariance_px2(0, 0), 0.0);
}

// Errors drawn from the covariance they are scored against: 39 % inside the
// 1-sigma ellipse, 95 % inside the 95 % one, NEES 2; twice too small a
// covariance is seen as such.
TEST(Consistency, MatchesATrueGaussian) {
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  const cv::Matx22d c(9.0, 2.0, 2.0, 4.0);
  const cv::Matx22d l = cv::Matx22d(3.0, 0.0, 2.0 / 3.0, std::sqrt(4.0 - 4.0 / 9.0));  // c = l l'
  hopnav::ConsistencyCounter right, overconfident;
  for (int k = 0; k < 20000; ++k) {
    const cv::Vec2d e = l * cv::Vec2d(unit(rng), unit(rng));
    right.add({e[0], e[1]}, c);
    overconfident.add({e[0], e[1]}, c * 0.5);
  }
  const hopnav::CovarianceConsistency r = right.result(), o = overconfident.result();
  EXPECT_NEAR(r.within_1sigma, 1.0 - std::exp(-0.5), 0.01);
  EXPECT_NEAR(r.within_95, 0.95, 0.01);
  EXPECT_NEAR(r.nees_mean, 2.0, 0.05);
  EXPECT_NEAR(o.nees_mean, 4.0, 0.1);
  EXPECT_LT(o.within_95, 0.85);
}
