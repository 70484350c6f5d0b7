// The per-frame matching geometry: which HOG layout a frame's footprint
// allows, and where in a tilted frame its window goes.
#include <gtest/gtest.h>

#include <cmath>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/localizer/matching_geometry.hpp"
#include "hopnav/sim/trajectory.hpp"
#include "support/synthetic_frames.hpp"

using hopnav::test::textured_frame;

namespace {

hopnav::CameraOptions camera() {
  hopnav::CameraOptions c;  // 640 x 480, the principal point in the middle
  c.fx = c.fy = 464.0;
  c.cx = 319.5;
  c.cy = 239.5;
  return c;
}

constexpr double kPxPerM = 2.0;  // LEVIR's map grid

// The window side the localiser would match for a frame at `altitude_m`.
int chosen_window(const hopnav::HopConfig& config, const Eigen::Quaterniond& attitude, double altitude_m) {
  const auto layouts = hopnav::matching_layouts(config.hog, config.localizer.geometry);
  const hopnav::MatchingGeometryOptions& g = config.localizer.geometry;
  const cv::Point2d offset = hopnav::window_offset_m(camera(), attitude, altitude_m, g);
  const int side = layouts.front().window + 2 * config.localizer.frame_margin_px;
  const hopnav::RectifiedFrame f = hopnav::rectify_frame(textured_frame(), camera(), attitude, altitude_m, kPxPerM,
                                                         side, {}, offset);
  const int k = hopnav::choose_layout(f, layouts, config.localizer.min_coverage);
  return k < 0 ? 0 : layouts[static_cast<size_t>(k)].window;
}

}  // namespace

TEST(MatchingGeometry, EveryLayoutHasADozenCellsAcrossItsWindow) {
  const hopnav::HopConfig c = hopnav::HopConfig::from_preset("hopnav");
  const auto layouts = hopnav::matching_layouts(c.hog, c.localizer.geometry);
  ASSERT_EQ(layouts.size(), 5u);
  EXPECT_EQ(layouts.front().window, 192);
  EXPECT_EQ(layouts.front().cell, 16);  // the fixed layout the hopnav preset had before
  EXPECT_EQ(layouts.back().window, 60);
  for (const auto& l : layouts) {
    EXPECT_EQ(l.window / l.cell, 12);
    EXPECT_EQ(l.block, 2 * l.cell);
    EXPECT_EQ(l.stride, l.cell);
  }
}

TEST(MatchingGeometry, ThePaperKeepsItsOneFixedLayoutBelowTheCamera) {
  const hopnav::HopConfig c = hopnav::HopConfig::from_preset("paper");
  const auto layouts = hopnav::matching_layouts(c.hog, c.localizer.geometry);
  ASSERT_EQ(layouts.size(), 1u);
  EXPECT_EQ(layouts.front().window, 192);
  EXPECT_EQ(layouts.front().cell, 32);
  const cv::Point2d offset =
      hopnav::window_offset_m(camera(), hopnav::attitude_quaternion(0, 0.5, 0), 100.0, c.localizer.geometry);
  EXPECT_EQ(offset, cv::Point2d(0, 0));
}

TEST(MatchingGeometry, AWindowThatCellsDoNotDivideIsAConfigurationError) {
  hopnav::HopConfig c = hopnav::HopConfig::from_preset("hopnav");
  c.localizer.geometry.windows = {192, 100};
  EXPECT_THROW(hopnav::matching_layouts(c.hog, c.localizer.geometry), hopnav::Error);
}

// The paper's altitudes on a 2 px/m map: at 60 m a 640 x 480 frame holds
// 83 x 62 m (124 px across), too little for the 192-px window that every
// frame had before (99.7 % of levir-2date's frames were not registered).
TEST(MatchingGeometry, TheWindowFollowsTheAltitude) {
  const hopnav::HopConfig c = hopnav::HopConfig::from_preset("hopnav");
  const Eigen::Quaterniond level = hopnav::attitude_quaternion(0, 0, 0);
  EXPECT_EQ(chosen_window(c, level, 60.0), 96);
  EXPECT_EQ(chosen_window(c, level, 75.0), 144);
  EXPECT_EQ(chosen_window(c, level, 150.0), 192);
  // 64 map px across the footprint's short side (31 m up) still registers,
  // 62 px (30 m) with the smallest window.
  EXPECT_GT(chosen_window(c, level, 31.0), 0);
  EXPECT_EQ(chosen_window(c, level, 30.0), 60);
  // With the paper's fixed window the 60 m frame is not registered at all.
  EXPECT_EQ(chosen_window(hopnav::HopConfig::from_preset("paper"), level, 60.0), 0);
}

// Pitched 40 degrees, the camera no longer sees the ground below it (half
// its vertical field of view is 27 degrees): a window there would be empty.
// Centred where the frame looks, 100 tan 40 = 84 m away, it is all ground.
TEST(MatchingGeometry, ATiltedFrameCentresItsWindowOnGroundItSees) {
  const hopnav::HopConfig c = hopnav::HopConfig::from_preset("hopnav");
  const Eigen::Quaterniond pitched = hopnav::attitude_quaternion(0, 40.0 * CV_PI / 180.0, 0);
  const cv::Point2d offset = hopnav::window_offset_m(camera(), pitched, 100.0, c.localizer.geometry);
  EXPECT_NEAR(std::hypot(offset.x, offset.y), 100.0 * std::tan(40.0 * CV_PI / 180.0), 0.5);
  EXPECT_NEAR(offset.x, 0.0, 0.5);  // along the nose, which points north
  EXPECT_EQ(chosen_window(c, pitched, 100.0), 192);
  hopnav::HopConfig at_nadir = c;
  at_nadir.localizer.geometry.placement = "nadir";
  EXPECT_EQ(chosen_window(at_nadir, pitched, 100.0), 0);
  // Looking near the horizon the window stays within one altitude.
  const Eigen::Quaterniond steep = hopnav::attitude_quaternion(0, 80.0 * CV_PI / 180.0, 0);
  const cv::Point2d far = hopnav::window_offset_m(camera(), steep, 100.0, c.localizer.geometry);
  EXPECT_NEAR(std::hypot(far.x, far.y), 100.0, 1e-6);
}
