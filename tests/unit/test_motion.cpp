#include <gtest/gtest.h>

#include <cmath>

#include "hopnav/geo/map_builder.hpp"
#include "hopnav/motion/feature_tracker.hpp"
#include "hopnav/motion/translation.hpp"
#include "hopnav/sim/frame_renderer.hpp"
#include "hopnav/sim/trajectory.hpp"
#include "support/demo_maps.hpp"
#include "support/test_data.hpp"

namespace {

constexpr double kDeg = M_PI / 180.0;

const hopnav::Map& world() { return hopnav::test::demo_map(); }

struct PairCase {
  double roll0, pitch0, yaw0, roll1, pitch1, yaw1;
  cv::Point2d step_en;  // metres
};

// Renders two frames of a camera over the demo world and estimates the step.
void check(const PairCase& c, const std::string& method, double tolerance_fraction) {
  hopnav::CameraOptions cam;  // 640 x 480, f = 464.5
  const double h = 2000.0, dt = 1.0;
  const cv::Point2d start = world().pixel_to_local({390.0, 390.0});
  const hopnav::CameraPose p0{start, h, hopnav::attitude_quaternion(c.roll0, c.pitch0, c.yaw0)};
  const hopnav::CameraPose p1{start + c.step_en, h, hopnav::attitude_quaternion(c.roll1, c.pitch1, c.yaw1)};
  hopnav::FrameRenderer renderer(world());
  hopnav::FeatureTracker tracker;
  tracker.track(renderer.render(cam, p0));
  const std::vector<hopnav::PointPair> pairs = tracker.track(renderer.render(cam, p1));
  ASSERT_GT(pairs.size(), 30u);
  hopnav::TranslationInput in;
  in.pairs = &pairs;
  in.camera = cam;
  in.attitude_previous = p0.attitude;
  in.attitude_current = p1.attitude;
  // The mean rate over the interval, in body axes, as a gyro would give it.
  const Eigen::AngleAxisd delta(p0.attitude.conjugate() * p1.attitude);
  in.body_rates = delta.axis() * delta.angle() / dt;
  in.altitude_m = h;
  in.dt_s = dt;
  const auto d = method == "homography" ? hopnav::translation_by_homography(in) : hopnav::translation_by_motion_field(in);
  ASSERT_TRUE(d.has_value());
  const cv::Point2d got(d->y(), d->x());  // (east, north)
  const double error = cv::norm(got - c.step_en);
  std::printf("%s: step (%.1f, %.1f) m, estimated (%.1f, %.1f) m, error %.1f m\n", method.c_str(), c.step_en.x,
              c.step_en.y, got.x, got.y, error);
  EXPECT_LT(error, tolerance_fraction * cv::norm(c.step_en) + 2.0);
}

}  // namespace

TEST(Translation, HomographyRecoversALevelStep) {
  check({0, 0, 0, 0, 0, 0, {120.0, -60.0}}, "homography", 0.03);
}

TEST(Translation, HomographyRecoversAStepWithRollPitchAndYaw) {
  check({2 * kDeg, -3 * kDeg, 30 * kDeg, -1 * kDeg, 2 * kDeg, 34 * kDeg, {-80.0, 140.0}}, "homography", 0.03);
}

TEST(Translation, MotionFieldRecoversALevelStep) {
  check({0, 0, 0, 0, 0, 0, {120.0, -60.0}}, "motion_field", 0.05);
}

TEST(Translation, MotionFieldRecoversAStepWithSmallRotation) {
  check({1 * kDeg, -1 * kDeg, 30 * kDeg, 0, 0, 31 * kDeg, {-80.0, 140.0}}, "motion_field", 0.10);
}

TEST(Translation, TooFewPointsGiveNothing) {
  std::vector<hopnav::PointPair> few(5, {{1, 1}, {2, 2}});
  hopnav::TranslationInput in;
  in.pairs = &few;
  in.altitude_m = 80;
  in.dt_s = 0.2;
  EXPECT_FALSE(hopnav::translation_by_homography(in).has_value());
  EXPECT_FALSE(hopnav::translation_by_motion_field(in).has_value());
  in.pairs = nullptr;
  EXPECT_FALSE(hopnav::translation_by_homography(in).has_value());
}
