// The CFOG descriptor and its matching, on the embedded demo imagery (two
// Sentinel-2 dates, 10 m px).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/eval/crop_trials.hpp"
#include "hopnav/features/cfog.hpp"
#include "hopnav/localizer/matcher.hpp"
#include "support/demo_maps.hpp"

using hopnav::test::demo_map;
using hopnav::test::demo_world;

namespace {
constexpr int kWindow = 96;
constexpr int kReach = 20;                       // the matcher's search square: +-20 px
const cv::Point kWindowAt(400, 380);             // a textured part of both dates
// The second date's frame around the window: the window and 8 px the cube's edge gradients see.
const cv::Rect kFrameArea(kWindowAt.x - 8, kWindowAt.y - 8, kWindow + 16, kWindow + 16);

std::vector<cv::Mat> cut(const std::vector<cv::Mat>& cube, cv::Rect r) {
  std::vector<cv::Mat> out;
  for (const cv::Mat& p : cube) out.push_back(p(r).clone());
  return out;
}

// The second date's window at kWindowAt and the first date's square the
// matcher searches for it around a prediction `off` px from it: the window's
// place lies at (kReach, kReach) - off in the square.
struct SearchedSquare {
  std::vector<cv::Mat> search, window;
};
SearchedSquare square_around(cv::Point off, const hopnav::CfogOptions& o) {
  const int border = hopnav::cfog_reach_px(o);
  const cv::Rect square(kWindowAt.x + off.x - kReach - border, kWindowAt.y + off.y - kReach - border,
                        kWindow + 2 * (kReach + border), kWindow + 2 * (kReach + border));
  const auto map_cube = hopnav::cfog_cube(demo_map().grey()(square), o, demo_map().valid()(square));
  return {cut(map_cube, cv::Rect(border, border, square.width - 2 * border, square.height - 2 * border)),
          cut(hopnav::cfog_cube(demo_world().grey()(kFrameArea), o), cv::Rect(8, 8, kWindow, kWindow))};
}

// The hopnav preset with a window (the tests' by default), 12 HOG cells
// across as the per-frame layouts have.
hopnav::HopConfig config_with_window(int window = kWindow) {
  hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  config.hog.window = window;
  config.hog.cell = window / 12;
  config.hog.block = 2 * config.hog.cell;
  config.hog.stride = config.hog.cell;
  return config;
}
}  // namespace

// Every pixel with gradient is a unit vector, of non-negative entries in the
// per-orientation planes; the planes are the same for the image and its
// negative (contrast that reverses between seasons or sensors).
TEST(Cfog, CubeIsUnitLengthAndBlindToContrastReversal) {
  const cv::Mat grey = demo_map().grey()(cv::Rect(300, 300, 128, 128)).clone();
  hopnav::CfogOptions per_orientation;
  per_orientation.max_harmonic = -1;
  for (const hopnav::CfogOptions& o : {per_orientation, hopnav::CfogOptions{}}) {
    const auto cube = hopnav::cfog_cube(grey, o);
    ASSERT_EQ(cube.size(), static_cast<size_t>(hopnav::cfog_planes(o)));
    cv::Mat energy = cv::Mat::zeros(grey.size(), CV_32F);
    for (const cv::Mat& p : cube) cv::accumulateSquare(p, energy);
    cv::Mat unit = cv::abs(energy - 1.0F) < 1e-4F;
    EXPECT_GT(cv::countNonZero(unit), 0.95 * static_cast<double>(grey.total()));
    const auto negative = hopnav::cfog_cube(255 - grey, o);
    for (size_t k = 0; k < cube.size(); ++k) EXPECT_LT(cv::norm(cube[k], negative[k], cv::NORM_INF), 1e-5);
  }
  ASSERT_EQ(hopnav::cfog_planes(per_orientation), 9);
  for (const cv::Mat& p : hopnav::cfog_cube(grey, per_orientation)) {
    double lo = 0.0;
    cv::minMaxLoc(p, &lo);
    EXPECT_GE(lo, 0.0);
  }
}

// The cube in the orientation cycle's harmonics is an orthonormal change of
// the per-orientation planes' basis, which no score sees: with every
// harmonic the match is the per-orientation one to float rounding, and up
// to the second (5 planes of 9, the default) the same place and nearly the
// same score, on both dates' squares around predictions up to 15 px off.
TEST(Cfog, TheHarmonicPlanesScoreAsThePerOrientationPlanes) {
  hopnav::CfogOptions per_orientation, every_harmonic, up_to_second, up_to_first;
  per_orientation.max_harmonic = -1;
  every_harmonic.max_harmonic = 4;
  up_to_second.max_harmonic = 2;
  up_to_first.max_harmonic = 1;
  ASSERT_EQ(hopnav::cfog_planes(every_harmonic), 9);
  ASSERT_EQ(hopnav::cfog_planes(up_to_second), 5);
  ASSERT_EQ(hopnav::cfog_planes(up_to_first), 3);
  double worst_all = 0.0, worst_second = 0.0, worst_first = 0.0, worst_place_second = 0.0, worst_place_first = 0.0;
  for (const cv::Point off : {cv::Point(-7, 5), cv::Point(0, 0), cv::Point(12, -9), cv::Point(-15, -15), cv::Point(4, 14)}) {
    const auto match = [&](const hopnav::CfogOptions& o) {
      const SearchedSquare square = square_around(off, o);
      return hopnav::cfog_match(square.search, square.window, o);
    };
    const hopnav::CfogMatch reference = match(per_orientation);
    const hopnav::CfogMatch all = match(every_harmonic), second = match(up_to_second), first = match(up_to_first);
    ASSERT_TRUE(reference.found && all.found && second.found && first.found);
    std::printf("off (%d, %d): score %.4f / %.4f / %.4f / %.4f, PSR %.3f / %.3f / %.3f / %.3f (per orientation / all / <= 2 / <= 1)\n",
                off.x, off.y, reference.score, all.score, second.score, first.score, reference.psr, all.psr, second.psr,
                first.psr);
    EXPECT_LT(cv::norm(all.top_left - reference.top_left), 1e-3);
    EXPECT_NEAR(all.psr, reference.psr, 1e-3);
    worst_all = std::max(worst_all, std::abs(all.score - reference.score));
    worst_second = std::max(worst_second, std::abs(second.score - reference.score));
    worst_first = std::max(worst_first, std::abs(first.score - reference.score));
    worst_place_second = std::max(worst_place_second, cv::norm(second.top_left - reference.top_left));
    worst_place_first = std::max(worst_place_first, cv::norm(first.top_left - reference.top_left));
  }
  std::printf("worst score difference: all %.2g, <= 2 %.2g, <= 1 %.2g; worst place difference <= 2 %.3f px, <= 1 %.3f px\n",
              worst_all, worst_second, worst_first, worst_place_second, worst_place_first);
  EXPECT_LT(worst_all, 1e-4);
  EXPECT_LT(worst_second, 1e-3);
  EXPECT_LT(worst_place_second, 0.01);
}

// Pixels next to invalid ones are zero: a frame's edge is not an edge of the ground.
TEST(Cfog, InvalidPixelsAndTheirNeighboursAreZero) {
  const cv::Mat grey = demo_map().grey()(cv::Rect(300, 300, 64, 64)).clone();
  cv::Mat valid(grey.size(), CV_8U, cv::Scalar(255));
  valid(cv::Rect(0, 0, 32, 64)).setTo(0);
  const hopnav::CfogOptions o;
  const auto cube = hopnav::cfog_cube(grey, o, valid);
  const int reach = hopnav::cfog_reach_px(o);
  for (const cv::Mat& p : cube) {
    EXPECT_EQ(cv::countNonZero(p(cv::Rect(0, 0, 32 + reach, 64))), 0);
    EXPECT_GT(cv::countNonZero(p(cv::Rect(32 + reach, 0, 32 - reach, 64))), 0);
  }
}

// The second date's window found in the first date's square around a
// prediction 7 px off: the dates' own georeference shift is ~2 px (18 m
// north, 6 m east), so the match lands within 3 px of the grid position, with
// a distinct peak; coarse to fine agrees with the full-resolution search.
TEST(Cfog, FindsTheSecondDateInTheFirstDatesSquare) {
  const hopnav::CfogOptions o;
  const SearchedSquare square = square_around({-7, 5}, o);
  const auto& search = square.search;
  const auto& window = square.window;
  const cv::Point2d truth(kReach + 7, kReach - 5);  // the window's top-left in the search square

  const hopnav::CfogMatch coarse_to_fine = hopnav::cfog_match(search, window, o);
  hopnav::CfogOptions full_options = o;
  full_options.coarse_to_fine = false;
  const hopnav::CfogMatch full = hopnav::cfog_match(search, window, full_options);
  ASSERT_TRUE(coarse_to_fine.found);
  ASSERT_TRUE(full.found);
  std::printf("second date found at (%.2f, %.2f) for (%.0f, %.0f): score %.3f, PSR %.2f (full resolution (%.2f, %.2f))\n",
              coarse_to_fine.top_left.x, coarse_to_fine.top_left.y, truth.x, truth.y, coarse_to_fine.score,
              coarse_to_fine.psr, full.top_left.x, full.top_left.y);
  EXPECT_LT(cv::norm(coarse_to_fine.top_left - truth), 3.0);
  EXPECT_LT(cv::norm(coarse_to_fine.top_left - full.top_left), 1.0);
  EXPECT_NEAR(coarse_to_fine.score, full.score, 0.05);
  EXPECT_GE(coarse_to_fine.score, o.min_score);
  EXPECT_GE(coarse_to_fine.psr, o.min_psr);
  EXPECT_FALSE(coarse_to_fine.on_edge);
  EXPECT_FALSE(full.on_edge);
}

// The same window searched around a prediction 22 px off, so that its place
// lies 2 px beyond the +-20 px square: the best place searched is on the
// square's border, which says only that the best may lie beyond. The match
// flags it, and the matcher refuses it for that reason, however high it
// scores: levir-low seed 2's track, cut by the map's edge, took 40 such
// border peaks 70-330 m off as fixes.
TEST(Cfog, APeakOnTheSquaresBorderIsFlaggedAndTheMatcherRefusesIt) {
  const hopnav::CfogOptions o;
  const SearchedSquare square = square_around({22, 0}, o);
  hopnav::CfogOptions full_options = o;
  full_options.coarse_to_fine = false;
  for (const hopnav::CfogOptions& options : {o, full_options}) {
    const hopnav::CfogMatch m = hopnav::cfog_match(square.search, square.window, options);
    ASSERT_TRUE(m.found);
    std::printf("beyond the square (coarse to fine %d): peak at (%.2f, %.2f), score %.3f, PSR %.2f\n",
                options.coarse_to_fine, m.top_left.x, m.top_left.y, m.score, m.psr);
    EXPECT_TRUE(m.on_edge);
    EXPECT_LT(m.top_left.x, 1.0);  // the square's left border, nearest the place
  }

  // The matcher, on the frame holding that window, predicted 22 px off.
  const hopnav::HopConfig config = config_with_window();
  ASSERT_EQ(config.search.coarse_side / 2, kReach);
  hopnav::Registrar registrar(demo_map(), config);
  const auto matcher = hopnav::make_matcher(demo_map(), config, config.localizer, registrar);
  hopnav::RectifiedFrame frame;
  frame.image = demo_world().grey()(kFrameArea).clone();
  frame.covered = cv::Mat(frame.image.size(), CV_8U, cv::Scalar(255));
  const cv::Point2d truth = registrar.centre_of(cv::Point2d(kWindowAt));
  const hopnav::LocalMatch near = matcher->match_near(frame, truth + cv::Point2d(3, 0));
  EXPECT_TRUE(near.fixed) << "inside the square, the place is found";
  EXPECT_LT(cv::norm(near.centre - truth), 3.0);
  const hopnav::LocalMatch beyond = matcher->match_near(frame, truth + cv::Point2d(22, 0));
  EXPECT_FALSE(beyond.fixed);
  EXPECT_EQ(beyond.refused, hopnav::Reason::registration_match_on_search_edge);
}

// A window of one place searched in a square that does not hold it: the
// peak is not distinct enough to pass the matcher's test.
TEST(Cfog, AWrongSquareFailsTheTest) {
  const hopnav::CfogOptions o;
  const int side = kWindow + 2 * kReach;
  const auto search = hopnav::cfog_cube(demo_map().grey()(cv::Rect(150, 560, side, side)), o);
  const auto window =
      cut(hopnav::cfog_cube(demo_world().grey()(cv::Rect(kWindowAt, cv::Size(kWindow, kWindow))), o),
          cv::Rect(0, 0, kWindow, kWindow));
  const hopnav::CfogMatch m = hopnav::cfog_match(search, window, o);
  ASSERT_TRUE(m.found);
  std::printf("wrong square: score %.3f, PSR %.2f\n", m.score, m.psr);
  EXPECT_FALSE(m.score >= o.min_score && m.psr >= o.min_psr) << "score " << m.score << " psr " << m.psr;
}

// A window is halved while it keeps min_matched_window_px across and the
// halved pixel stays within max_matched_pixel_m.
TEST(Cfog, AWindowIsHalvedWhileItStaysWideAndItsPixelFine) {
  hopnav::CfogOptions o;
  ASSERT_EQ(o.min_matched_window_px, 96);
  ASSERT_DOUBLE_EQ(o.max_matched_pixel_m, 1.0);
  EXPECT_EQ(hopnav::cfog_halvings(192, 2.0, o), 1);  // LEVIR's 0.5 m: 96 px at 1 m
  EXPECT_EQ(hopnav::cfog_halvings(144, 2.0, o), 0);  // 72 px would be too few
  EXPECT_EQ(hopnav::cfog_halvings(96, 2.0, o), 0);
  EXPECT_EQ(hopnav::cfog_halvings(384, 4.0, o), 2);  // 0.25 m: 96 px at 1 m
  EXPECT_EQ(hopnav::cfog_halvings(384, 2.0, o), 1);  // a 2 m pixel would be too coarse
  EXPECT_EQ(hopnav::cfog_halvings(192, 3.15, o), 1);
  EXPECT_EQ(hopnav::cfog_halvings(192, 0.1, o), 0);  // Sentinel-2's 10 m stays as it is
  o.min_matched_window_px = 0;
  EXPECT_EQ(hopnav::cfog_halvings(384, 4.0, o), 0);
}

// The matcher on the map halved once (the demo's 10 m made 20 m by allowing
// that pixel) finds the second date's crops where the matcher at the map's
// own resolution does: the level's pixels are mapped back onto the map's,
// whatever the window's place in the frame (the crops' odd and even
// offsets).
TEST(Cfog, AWindowMatchedOnTheHalvedMapIsFoundWhereTheMapsOwnLevelFindsIt) {
  hopnav::HopConfig config = config_with_window(192);
  config.localizer.matcher = "cfog";
  hopnav::Registrar registrar(demo_map(), config);
  hopnav::LocalizerOptions halved = config.localizer, own = config.localizer;
  halved.cfog.max_matched_pixel_m = 25.0;
  own.cfog.min_matched_window_px = 0;
  ASSERT_EQ(hopnav::cfog_halvings(192, demo_map().px_per_m(), halved.cfog), 1);
  const auto on_halved = hopnav::make_matcher(demo_map(), config, halved, registrar);
  const auto on_own = hopnav::make_matcher(demo_map(), config, own, registrar);
  // An even margin puts the window on the level's pixels, an odd one a
  // frame pixel after them: the level's window then starts one pixel late.
  for (const int margin : {8, 9}) {
    hopnav::CropTrialOptions o;
    o.count = 60;
    o.seed = 7;
    o.max_shift_px = 10.0;
    o.frame_margin = margin;
    const auto a = hopnav::run_crop_trials(demo_map(), demo_world(), registrar, o, hopnav::locate_by(*on_halved));
    const auto b = hopnav::run_crop_trials(demo_map(), demo_world(), registrar, o, hopnav::locate_by(*on_own));
    ASSERT_EQ(a.size(), b.size());
    int both = 0, together = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      if (!a[i].result.fixed || !b[i].result.fixed) continue;
      ++both;
      together += cv::norm(a[i].result.centre - b[i].result.centre) < 1.0;
    }
    std::printf("halved, margin %d: %zu crops, fixed within 3 px %.0f %% (own level %.0f %%), both fixed %d, within 1 px of each other %d\n",
                margin, a.size(), 100 * hopnav::fraction_within(a, 3.0, true), 100 * hopnav::fraction_within(b, 3.0, true),
                both, together);
    ASSERT_GE(both, static_cast<int>(a.size()) / 2);
    EXPECT_GE(together, 0.9 * both) << "margin " << margin;
    EXPECT_GE(hopnav::fraction_within(a, 3.0, true), 0.5) << "margin " << margin;
  }
}

// The second opinion (CfogOptions::agree_px): second-date crops of the demo
// searched around a prediction up to 15 px off, and in squares 120 px from
// the truth that cannot hold it, by the CFOG matcher with and without it. It
// only ever adds fixes, every one it adds lies where the truth is (within the
// dates' own ~2 px shift and a pixel), and none in the wrong squares.
TEST(Cfog, ASecondDescriptorAgreeingMakesAnIndistinctRightPeakAFixAndNoWrongOne) {
  const hopnav::HopConfig config = config_with_window();
  hopnav::Registrar registrar(demo_map(), config);
  hopnav::LocalizerOptions alone = config.localizer;
  alone.cfog.agree_px = 0.0;
  const auto with = hopnav::make_matcher(demo_map(), config, config.localizer, registrar);
  const auto without = hopnav::make_matcher(demo_map(), config, alone, registrar);
  for (const double wrong_offset : {0.0, 120.0}) {
    hopnav::CropTrialOptions o;
    o.count = 120;
    o.seed = 5;
    o.wrong_offset_px = wrong_offset;
    const auto a = hopnav::run_crop_trials(demo_map(), demo_world(), registrar, o, hopnav::locate_by(*with));
    const auto b = hopnav::run_crop_trials(demo_map(), demo_world(), registrar, o, hopnav::locate_by(*without));
    ASSERT_EQ(a.size(), b.size());
    int added = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_TRUE(a[i].result.fixed || !b[i].result.fixed) << i << ": a fix of CFOG alone was lost";
      if (a[i].result.fixed && !b[i].result.fixed) {
        ++added;
        EXPECT_LT(a[i].error_px, 4.0) << i;
        std::printf("  added: error %.1f px, score %.3f, psr %.2f, %.1f px from the prediction\n", a[i].error_px, 1 - a[i].result.md, a[i].result.psr, cv::norm(a[i].result.centre - a[i].predicted));
      }
    }
    std::printf("%s squares: %zu crops, %d fixes added by the second opinion\n", wrong_offset > 0 ? "wrong" : "right",
                a.size(), added);
    if (wrong_offset > 0) {
      EXPECT_EQ(added, 0);
    } else {
      EXPECT_GE(added, 1) << "the second opinion rescued no indistinct right peak";
    }
  }
}
