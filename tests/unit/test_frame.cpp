// The rectifier's coverage mask: which output pixels the raw frame covers.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "hopnav/frame/frame_rectifier.hpp"
#include "hopnav/sim/trajectory.hpp"
#include "support/synthetic_frames.hpp"

using hopnav::test::textured_frame;

namespace {

hopnav::CameraOptions camera() {
  hopnav::CameraOptions c;
  c.fx = c.fy = 500.0;
  c.cx = 319.5;
  c.cy = 239.5;
  return c;
}

// Covered pixels, one pixel in from the mask's edge, hold image. Outside it
// the image reaches a fringe further: bilinear sampling of a reduced pyramid
// level blends its last pixel, which stands for several raw ones, with the
// border (in a steep view many output pixels: `fringe` of the covered count).
void expect_mask_matches_image(const hopnav::RectifiedFrame& f, double fringe = 0.02) {
  cv::Mat inner, outer;
  cv::erode(f.covered, inner, cv::Mat());
  cv::dilate(f.covered, outer, cv::Mat());
  EXPECT_EQ(cv::countNonZero((f.image == 0) & (inner > 0)), 0);
  EXPECT_LE(cv::countNonZero((f.image > 0) & (outer == 0)), fringe * cv::countNonZero(f.covered));
}

TEST(FrameCoverage, NadirFootprintSmallerThanTheWindowCoversItsShare) {
  // 640 x 480 px at f = 500 from 125 m: 160 m x 120 m, at 1 px/m 160 x 120 px.
  const hopnav::RectifiedFrame f =
      hopnav::rectify_frame(textured_frame(), camera(), hopnav::attitude_quaternion(0, 0, 0), 125.0, 1.0, 208);
  EXPECT_NEAR(f.coverage(192), 160.0 * 120.0 / (192.0 * 192.0), 0.01);
  // 161 x 121: the rasteriser keeps pixels whose centres lie on the edge.
  EXPECT_NEAR(cv::countNonZero(f.covered), 160 * 120, 2 * (160 + 120));
  expect_mask_matches_image(f);
}

TEST(FrameCoverage, HighFlightCoversTheWholeWindow) {
  const hopnav::RectifiedFrame f =
      hopnav::rectify_frame(textured_frame(), camera(), hopnav::attitude_quaternion(0.1, -0.05, 0.7), 1000.0, 1.0, 208);
  EXPECT_DOUBLE_EQ(f.coverage(192), 1.0);
  expect_mask_matches_image(f);
}

TEST(FrameCoverage, YawedFootprintIsTheRotatedRectangle) {
  const hopnav::RectifiedFrame f =
      hopnav::rectify_frame(textured_frame(), camera(), hopnav::attitude_quaternion(0, 0, 0.6), 125.0, 1.0, 208);
  EXPECT_NEAR(cv::countNonZero(f.covered), 160 * 120, 2 * (160 + 120));
  expect_mask_matches_image(f);
}

TEST(FrameCoverage, HorizonInViewCoversOnlyTheGroundSide) {
  // Pitched 72 degrees with a 51 degree vertical field of view: one edge of
  // the frame sees sky, so the frame's rectangle has no finite image.
  const hopnav::RectifiedFrame f =
      hopnav::rectify_frame(textured_frame(), camera(), hopnav::attitude_quaternion(0, 1.25, 0), 20.0, 1.0, 208);
  const double c = f.coverage(192);
  EXPECT_GT(c, 0.05);
  EXPECT_LT(c, 1.0);
  expect_mask_matches_image(f, 0.15);
}

}  // namespace
