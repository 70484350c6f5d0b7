#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "hopnav/core/statistics.hpp"
#include "hopnav/motion/lucas_kanade.hpp"
#include "hopnav/sim/frame_renderer.hpp"
#include "hopnav/sim/trajectory.hpp"
#include "support/demo_maps.hpp"

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kWindow = 13;
constexpr int kLevels = 3;

// A frame of the demo world as the tracker sees it: rendered at 2000 m, at half size.
cv::Mat half_frame(cv::Point2d offset_m, double yaw) {
  const hopnav::Map& world = hopnav::test::demo_map();
  hopnav::CameraOptions cam;
  const cv::Point2d start = world.pixel_to_local({390.0, 390.0});
  hopnav::FrameRenderer renderer(world);
  const cv::Mat raw = renderer.render(cam, {start + offset_m, 2000.0, hopnav::attitude_quaternion(0, 0, yaw)});
  cv::Mat half;
  cv::resize(raw, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  return half;
}

std::vector<cv::Point2f> corners(const cv::Mat& image) {
  std::vector<cv::Point2f> points;
  cv::goodFeaturesToTrack(image, points, 150, 0.01, 6);
  return points;
}

}  // namespace

TEST(LucasKanade, SameTracksAsOpenCvsPyramidalLk) {
  // A step of ~28 frame px with a 3 degree yaw: every level takes part.
  const cv::Mat a = half_frame({0, 0}, 0), b = half_frame({70.0, -40.0}, 3 * kDeg);
  const std::vector<cv::Point2f> points = corners(a);
  ASSERT_GT(points.size(), 100u);
  const cv::Size win(kWindow, kWindow);
  std::vector<cv::Mat> pa, pb;
  cv::buildOpticalFlowPyramid(a, pa, win, kLevels, true);
  cv::buildOpticalFlowPyramid(b, pb, win, kLevels, true);
  std::vector<cv::Point2f> theirs = points, ours = points;
  std::vector<uchar> their_ok, our_ok;
  cv::calcOpticalFlowPyrLK(pa, pb, points, theirs, their_ok, cv::noArray(), win, kLevels,
                           cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01),
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  hopnav::LkPyramid qa, qb;
  qa.build(a, kLevels, kWindow);
  qb.build(b, kLevels, kWindow);
  hopnav::LkOptions options;
  options.window_px = kWindow;
  hopnav::track_lucas_kanade(qa, qb, points, ours, our_ok, kLevels, options);

  int same_status = 0;
  std::vector<double> differences, motion;
  for (size_t i = 0; i < points.size(); ++i) {
    same_status += their_ok[i] == our_ok[i];
    if (their_ok[i] && our_ok[i]) {
      differences.push_back(cv::norm(theirs[i] - ours[i]));
      motion.push_back(cv::norm(theirs[i] - points[i]));
    }
  }
  std::printf("%zu points, %d same status, tracked %.1f px (median); difference median %.4f px, p95 %.4f px\n",
              points.size(), same_status, hopnav::median(motion), hopnav::median(differences),
              hopnav::percentile(differences, 95));
  EXPECT_GE(same_status, static_cast<int>(points.size()) - 2);
  EXPECT_GT(hopnav::median(motion), 10.0);
  EXPECT_LT(hopnav::median(differences), 0.005);
  EXPECT_LT(hopnav::percentile(differences, 95), 0.05);
}

TEST(LucasKanade, FindsAKnownSubPixelShift) {
  const cv::Mat a = half_frame({0, 0}, 0);
  const cv::Point2f shift(5.3f, -3.7f);
  cv::Mat b;
  const cv::Matx23d move(1, 0, shift.x, 0, 1, shift.y);
  cv::warpAffine(a, b, move, a.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT_101);
  const std::vector<cv::Point2f> points = corners(a);
  hopnav::LkPyramid qa, qb;
  qa.build(a, kLevels, kWindow);
  qb.build(b, kLevels, kWindow);
  std::vector<cv::Point2f> at = points;  // no guess: the pyramid finds it
  std::vector<uchar> ok;
  hopnav::track_lucas_kanade(qa, qb, points, at, ok, kLevels, {});
  std::vector<double> errors;
  for (size_t i = 0; i < points.size(); ++i) {
    const cv::Point2f p = points[i];
    const bool interior = p.x > 20 && p.y > 20 && p.x < a.cols - 20 && p.y < a.rows - 20;
    if (!interior) continue;
    ASSERT_TRUE(ok[i]) << "point " << p;
    errors.push_back(cv::norm(at[i] - (p + shift)));
  }
  ASSERT_GT(errors.size(), 50u);
  std::printf("%zu interior points, error median %.4f px, max %.4f px\n", errors.size(), hopnav::median(errors),
              *std::max_element(errors.begin(), errors.end()));
  // LK's bilinear model of a cubic-resampled shift leaves a bias: OpenCV's
  // own LK is 0.072 px off here (median) too, ours 0.072.
  EXPECT_LT(hopnav::median(errors), 0.1);
  EXPECT_LT(hopnav::percentile(errors, 95), 0.2);
}

TEST(LucasKanade, FlatWindowsAndPointsOffTheImageFail) {
  const cv::Mat textured = half_frame({0, 0}, 0);
  const cv::Mat flat(textured.size(), CV_8U, cv::Scalar(128));
  hopnav::LkPyramid qt, qf;
  qt.build(textured, kLevels, kWindow);
  qf.build(flat, kLevels, kWindow);
  const std::vector<cv::Point2f> points = {{160, 120}, {60, 60}};
  std::vector<cv::Point2f> at = points;
  std::vector<uchar> ok;
  hopnav::track_lucas_kanade(qf, qt, points, at, ok, kLevels, {});
  EXPECT_EQ(ok, (std::vector<uchar>{0, 0})) << "a flat template has nothing to track";

  const std::vector<cv::Point2f> inside = corners(textured);
  ASSERT_FALSE(inside.empty());
  std::vector<cv::Point2f> far = {inside[0], {-500.0f, 40.0f}};
  at = {inside[0], {-500.0f, 40.0f}};
  hopnav::track_lucas_kanade(qt, qt, far, at, ok, kLevels, {});
  EXPECT_EQ(ok, (std::vector<uchar>{1, 0}));
  EXPECT_LT(cv::norm(at[0] - inside[0]), 0.01) << "a frame against itself stays put";

  // A guess that is not a number fails its track and touches no memory.
  const std::vector<cv::Point2f> twice = {inside[0], inside[0]};
  at = {inside[0], {std::nanf(""), inside[0].y}};
  hopnav::track_lucas_kanade(qt, qt, twice, at, ok, kLevels, {});
  EXPECT_EQ(ok, (std::vector<uchar>{1, 0}));
}

TEST(LkPyramid, HasAsManyLevelsAsOpenCvsForTheWindow) {
  for (const cv::Size size : {cv::Size(320, 240), cv::Size(64, 48), cv::Size(30, 200)}) {
    const cv::Mat image(size, CV_8U, cv::Scalar(0));
    std::vector<cv::Mat> theirs;
    const int their_levels = cv::buildOpticalFlowPyramid(image, theirs, cv::Size(kWindow, kWindow), 5, false);
    hopnav::LkPyramid ours;
    ours.build(image, 5, kWindow);
    EXPECT_EQ(ours.levels(), their_levels) << size;
    for (int k = 0; k <= ours.levels(); ++k) EXPECT_EQ(ours.size(k), theirs[static_cast<size_t>(k)].size()) << size;
  }
}
