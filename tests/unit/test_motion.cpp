#include <gtest/gtest.h>

#include <algorithm>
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

// A barrel lens (the paper's camera: k1 -0.35) pulls the frame's edges in,
// so tracks there move less than a pinhole's: the step is found through the
// lens model, and would come out short without it.
TEST(Translation, HomographyUndistortsTracksThroughTheLensModel) {
  hopnav::CameraOptions cam;
  cam.distortion = {-0.34976, 0.13707, 0.00064, -0.00018, 0.0};
  const double h = 2000.0;
  const cv::Point2d start = world().pixel_to_local({390.0, 390.0});
  const cv::Point2d step_en(120.0, -60.0);
  hopnav::FrameRenderer renderer(world());
  hopnav::RenderEffects lens;
  lens.distortion = cam.distortion;
  const auto frame_at = [&](cv::Point2d en) {
    const hopnav::CameraPose pose{en, h, hopnav::attitude_quaternion(0, 0, 0)};
    return renderer.render(cam, [&](double) { return pose; }, lens);
  };
  hopnav::FeatureTracker tracker;
  tracker.track(frame_at(start));
  const std::vector<hopnav::PointPair> pairs = tracker.track(frame_at(start + step_en));
  ASSERT_GT(pairs.size(), 30u);
  hopnav::TranslationInput in;
  in.pairs = &pairs;
  in.camera = cam;
  in.attitude_previous = in.attitude_current = hopnav::attitude_quaternion(0, 0, 0);
  in.altitude_m = h;
  in.dt_s = 1.0;
  const auto error_of = [&](const hopnav::TranslationInput& input) {
    const auto d = hopnav::translation_by_homography(input);
    return d ? cv::norm(cv::Point2d(d->y(), d->x()) - step_en) : 1e9;
  };
  const double through_lens = error_of(in);
  in.camera.distortion.clear();
  const double as_pinhole = error_of(in);
  std::printf("step 134 m: error %.2f m through the lens model, %.2f m as a pinhole\n", through_lens, as_pinhole);
  EXPECT_LT(through_lens, 0.03 * cv::norm(step_en));
  EXPECT_GT(as_pinhole, 2.0 * through_lens);
}

namespace {
// Median image motion (raw frame px) of the pairs between two frames of a
// level camera 2000 m up, stepped (east, north) metres, tracked at `scale`.
cv::Point2d median_motion(double scale, cv::Point2d step_en, size_t* tracks = nullptr) {
  hopnav::CameraOptions cam;
  const cv::Point2d start = world().pixel_to_local({390.0, 390.0});
  hopnav::FrameRenderer renderer(world());
  hopnav::TrackerOptions options;
  options.track_scale = scale;
  hopnav::FeatureTracker tracker(options);
  tracker.track(renderer.render(cam, {start, 2000.0, hopnav::attitude_quaternion(0, 0, 0)}));
  const auto pairs = tracker.track(renderer.render(cam, {start + step_en, 2000.0, hopnav::attitude_quaternion(0, 0, 0)}));
  if (tracks) *tracks = pairs.size();
  std::vector<double> dx, dy;
  for (const auto& p : pairs) {
    dx.push_back(p.current.x - p.previous.x);
    dy.push_back(p.current.y - p.previous.y);
  }
  std::sort(dx.begin(), dx.end());
  std::sort(dy.begin(), dy.end());
  return dx.empty() ? cv::Point2d() : cv::Point2d(dx[dx.size() / 2], dy[dy.size() / 2]);
}
}  // namespace

TEST(Tracker, HalfSizeTrackingGivesPairsInRawFramePixels) {
  // 120 m east and 60 m south from 2000 m at f = 464.5 px: the ground moves
  // 27.9 px left and 13.9 px up in a north-up image (camera x = east).
  const cv::Point2d step(120.0, -60.0);
  size_t full_tracks = 0, half_tracks = 0;
  const cv::Point2d full = median_motion(1.0, step, &full_tracks);
  const cv::Point2d half = median_motion(0.5, step, &half_tracks);
  const cv::Point2d expected(-120.0 / 2000.0 * 464.528, -60.0 / 2000.0 * 464.039);
  std::printf("full size %zu tracks (%.2f, %.2f) px, half size %zu tracks (%.2f, %.2f) px, expected (%.2f, %.2f)\n",
              full_tracks, full.x, full.y, half_tracks, half.x, half.y, expected.x, expected.y);
  EXPECT_GT(half_tracks, 60u);
  EXPECT_LT(cv::norm(half - full), 0.5);
  EXPECT_LT(cv::norm(half - expected), 1.0);
}

TEST(Tracker, AfterAResetTheNextFrameStartsNewTracks) {
  hopnav::CameraOptions cam;
  const cv::Point2d start = world().pixel_to_local({390.0, 390.0});
  hopnav::FrameRenderer renderer(world());
  hopnav::FeatureTracker tracker;
  const auto frame = [&](double east) {
    return renderer.render(cam, {start + cv::Point2d(east, 0.0), 2000.0, hopnav::attitude_quaternion(0, 0, 0)});
  };
  EXPECT_TRUE(tracker.track(frame(0.0)).empty());
  EXPECT_GT(tracker.track(frame(40.0)).size(), 60u);
  tracker.reset();
  EXPECT_TRUE(tracker.track(frame(80.0)).empty());  // nothing to pair with
  EXPECT_GT(tracker.track(frame(120.0)).size(), 60u);
}

// Each frame's tracks start from the last frame's image motion. A single
// jump (the UAV kidnapped 900 m east: 209 px at 2000 m) is found by the
// whole-frame shift and the frames after it start from the motion before
// it, which they go on with: one retry (two when the next frame started from
// the jump's motion). A lasting change of motion (40 m a
// frame, then 900 m a frame) is a jump twice, then the new motion: two.
TEST(Tracker, AJumpIsRetriedOnceAndALastingChangeOfMotionTwice) {
  hopnav::CameraOptions cam;
  const cv::Point2d start = world().pixel_to_local({150.0, 390.0});  // room to fly 4 km east
  hopnav::FrameRenderer renderer(world());
  const auto fly = [&](const std::vector<cv::Point2d>& path_en) {
    hopnav::FeatureTracker tracker;
    std::vector<size_t> tracks;
    for (const cv::Point2d& en : path_en) {
      tracks.push_back(tracker.track(renderer.render(cam, {start + en, 2000.0, hopnav::attitude_quaternion(0, 0, 0)})).size());
    }
    return std::make_pair(tracker.retries(), tracks);
  };
  constexpr double kJumpM = 900.0;  // 209 px, beyond what LK's pyramid starts from 9 px can reach
  std::vector<cv::Point2d> kidnapped, gust;
  for (int k = 0; k < 8; ++k) {
    kidnapped.emplace_back(40.0 * k + (k >= 4 ? kJumpM : 0.0), 0.0);
    gust.emplace_back(k < 4 ? 40.0 * k : 120.0 + kJumpM * (k - 3), 0.0);
  }
  for (const auto& [name, path] : {std::pair{"kidnapped", kidnapped}, std::pair{"gust", gust}}) {
    const auto [retries, tracks] = fly(path);
    std::printf("%s: %d retries, tracks", name, retries);
    for (size_t n : tracks) std::printf(" %zu", n);
    std::printf("\n");
    EXPECT_EQ(retries, std::string(name) == "kidnapped" ? 1 : 2) << name;
    // 900 m is a third of the frame: fewer corners are seen in both.
    for (size_t k = 1; k < tracks.size(); ++k) EXPECT_GE(tracks[k], 30u) << name << ", frame " << k;
  }
}

// The backward check runs on the finest level only (lk_backward_levels 0),
// starting from the common motion. A yawing vehicle moves the frame's corners
// far from the median shift (17 px at a corner for 4 degrees, half size):
// started from the fitted rotation, tracks survive a turn as they do with the
// full pyramid (from the median shift alone 4 degrees kept 101 of 139).
TEST(Tracker, SingleLevelBackwardCheckKeepsTracksThroughAYaw) {
  hopnav::CameraOptions cam;
  const cv::Point2d start = world().pixel_to_local({390.0, 390.0});
  hopnav::FrameRenderer renderer(world());
  for (const double yaw_deg : {2.0, 4.0, 8.0}) {
    size_t kept[2] = {0, 0};
    for (const int levels : {0, 3}) {
      hopnav::TrackerOptions options;
      options.lk_backward_levels = levels;
      hopnav::FeatureTracker tracker(options);
      tracker.track(renderer.render(cam, {start, 2000.0, hopnav::attitude_quaternion(0, 0, 0)}));
      const auto pairs = tracker.track(renderer.render(
          cam, {start + cv::Point2d(60.0, 30.0), 2000.0, hopnav::attitude_quaternion(0, 0, yaw_deg * kDeg)}));
      kept[levels == 0 ? 0 : 1] = pairs.size();
    }
    std::printf("yaw %.0f deg: %zu tracks with a one-level backward check, %zu with four\n", yaw_deg, kept[0],
                kept[1]);
    EXPECT_GT(kept[0], 60u);
    EXPECT_GT(static_cast<double>(kept[0]), 0.8 * static_cast<double>(kept[1]));
  }
}
