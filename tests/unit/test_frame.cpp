// The rectifier's coverage mask: which output pixels the raw frame covers.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "hopnav/frame/camera_model.hpp"
#include "hopnav/frame/pyramid_sampling.hpp"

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

// The lens path as its definition: every output pixel's ground point through
// the pinhole model, distorted by cv::projectPoints, sampled bilinearly from
// the whole frame blurred for the pyramid level (the rectifier blurs only
// the part it reads and computes the map itself).
hopnav::RectifiedFrame reference_lens_rectification(const cv::Mat& raw, const hopnav::CameraOptions& camera,
                                                    const hopnav::CameraPose& pose, double px_per_m, int side) {
  const double c = (side - 1) / 2.0;
  Eigen::Matrix3d ground_from_out;
  ground_from_out << 1.0 / px_per_m, 0, -c / px_per_m, 0, -1.0 / px_per_m, c / px_per_m, 0, 0, 1;
  const Eigen::Matrix3d frame_from_out = hopnav::ground_from_frame(camera, pose).inverse() * ground_from_out;
  const Eigen::Vector3d p0 = frame_from_out * Eigen::Vector3d(c, c, 1), p1 = frame_from_out * Eigen::Vector3d(c + 1, c, 1);
  const int level = hopnav::pyramid_level_for((p1.head<2>() / p1.z() - p0.head<2>() / p0.z()).norm(), 6);
  std::vector<cv::Point3d> rays;
  for (int b = 0; b < side; ++b) {
    for (int a = 0; a < side; ++a) {
      const Eigen::Vector3d p = frame_from_out * Eigen::Vector3d(a, b, 1);
      rays.emplace_back((p.x() / p.z() - camera.cx) / camera.fx, (p.y() / p.z() - camera.cy) / camera.fy, 1.0);
    }
  }
  const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, camera.distortion, pixels);
  cv::Mat map(side, side, CV_32FC2);
  hopnav::RectifiedFrame out;
  out.covered = cv::Mat::zeros(side, side, CV_8U);
  for (int i = 0; i < side * side; ++i) {
    const cv::Point2f q(static_cast<float>(pixels[i].x), static_cast<float>(pixels[i].y));
    map.at<cv::Point2f>(i / side, i % side) = q;
    if (q.x >= 0 && q.y >= 0 && q.x <= raw.cols - 1 && q.y <= raw.rows - 1) out.covered.at<uchar>(i / side, i % side) = 255;
  }
  cv::Mat blurred = raw;
  if (level > 0) cv::GaussianBlur(raw, blurred, cv::Size(), 0.5 * std::pow(2.0, level));
  cv::remap(blurred, out.image, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

// Through the paper's barrel lens: a frame larger than the window (only a
// part of it read and blurred), one whose edges cross the window, and one
// seen tilted and yawed, at pyramid levels 0 to 2.
TEST(FrameRectifier, ALensDistortedFrameIsSampledThroughItsLensModel) {
  hopnav::CameraOptions lens = camera();
  lens.distortion = {-0.34976, 0.13707, 0.00064, -0.00018, 0.0};
  cv::Mat raw = textured_frame();
  cv::GaussianBlur(raw, raw, cv::Size(), 1.5);  // texture a bilinear sample can tell apart
  struct View {
    double altitude_m, px_per_m, roll, pitch, yaw;
  };
  for (const View& v : {View{1000.0, 0.25, 0, 0, 0}, View{500.0, 1.0, 0, 0, 0}, View{125.0, 1.0, 0, 0, 0},
                        View{300.0, 0.5, 0.15, -0.1, 0.8}}) {
    const hopnav::CameraPose pose{{0.0, 0.0}, v.altitude_m, hopnav::attitude_quaternion(v.roll, v.pitch, v.yaw)};
    const hopnav::RectifiedFrame got =
        hopnav::rectify_frame(raw, lens, pose.attitude, v.altitude_m, v.px_per_m, 208, lens.distortion);
    const hopnav::RectifiedFrame want = reference_lens_rectification(raw, lens, pose, v.px_per_m, 208);
    SCOPED_TRACE(v.altitude_m);
    EXPECT_GT(cv::countNonZero(want.covered), 1000);
    // The same pixels covered but for rounding at the edge, and the same
    // grey levels but for the last bit of the map's arithmetic.
    EXPECT_LE(cv::countNonZero(got.covered != want.covered), 208);
    EXPECT_LE(cv::norm(got.image, want.image, cv::NORM_INF), 1.0);
    EXPECT_LE(cv::countNonZero(got.image != want.image), 0.01 * 208 * 208);
  }
}

}  // namespace
