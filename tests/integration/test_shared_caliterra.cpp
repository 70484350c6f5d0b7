// Inter-frame translation on REAL drone frames (../shared/data/caliterra-frames,
// 1000 x 750, one frame every 2-3 s) against the camera's consumer GPS.
//
// The frames carry no attitude and no height above ground, so the test brings
// a model of both, stated here because the figures depend on it:
// - attitude: nadir (the camera hangs level; roll = pitch = 0). The yaw change
//   between two frames is measured from the tracks themselves (the in-image
//   rotation of a similarity fit), standing in for the gyro. The absolute
//   heading of a straight run of frames is the course of its GPS end points
//   (NOTES.md: the image top points along the flight, within 10-20 deg), so
//   directions are compared only as the turn WITHIN a run, never the run's course.
// - height: 58 m above ground for every frame, the NOTES' estimate from image
//   scale (GPS altitude of this camera is unusable as AGL).
// GPS is good to about 5-10 m per fix (NOTES), so single 9 m steps are compared
// in distribution (medians), and straight runs over their whole length.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/calib3d.hpp>
#include <sstream>

#include "hopnav/core/statistics.hpp"
#include "hopnav/motion/feature_tracker.hpp"
#include "hopnav/motion/translation.hpp"
#include "hopnav/sim/trajectory.hpp"
#include "support/test_data.hpp"

namespace {

constexpr double kHeightAboveGround = 58.0;  // NOTES.md, from image scale
constexpr double kMinStepForDirection = 5.0;  // m; shorter GPS steps have no usable direction
constexpr double kEarthRadius = 6378137.0;
// Frames 2-3 s apart move by up to ~200 px: two pyramid levels more than the
// default (made for 5 Hz video) let LK follow.
constexpr int kPyramidLevels = 5;
constexpr double kMaxYawChangeInRun = 20.0 * M_PI / 180.0;  // larger: a strip turn, LK cannot follow

struct GpsFrame {
  std::string file;
  double time_s;
  cv::Point2d east_north;
};

std::vector<GpsFrame> read_gps(const std::string& dir) {
  std::ifstream in(dir + "/gps.csv");
  std::string line;
  std::getline(in, line);  // header
  std::vector<GpsFrame> frames;
  std::vector<std::pair<double, double>> lat_lon;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string file, time, lat, lon;
    std::getline(row, file, ',');
    std::getline(row, time, ',');
    std::getline(row, lat, ',');
    std::getline(row, lon, ',');
    // 2014-10-19T18:20:51Z: only the time of day matters, the flight is 3 min.
    const double t = std::stod(time.substr(11, 2)) * 3600 + std::stod(time.substr(14, 2)) * 60 +
                     std::stod(time.substr(17, 2));
    frames.push_back({file, t, {}});
    lat_lon.emplace_back(std::stod(lat), std::stod(lon));
  }
  const double lat0 = lat_lon.front().first * M_PI / 180, lon0 = lat_lon.front().second * M_PI / 180;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double lat = lat_lon[i].first * M_PI / 180, lon = lat_lon[i].second * M_PI / 180;
    frames[i].east_north = {kEarthRadius * std::cos(lat0) * (lon - lon0), kEarthRadius * (lat - lat0)};
  }
  return frames;
}

hopnav::CameraOptions caliterra_camera() {
  hopnav::CameraOptions camera;  // NOTES.md: nominal pinhole for the 1000 x 750 frames
  camera.width = 1000;
  camera.height = 750;
  camera.fx = camera.fy = 726.1;
  camera.cx = 500.0;
  camera.cy = 375.0;
  return camera;
}

// Yaw change of a nadir camera from its tracks: the ground turns in the image
// by minus the yaw change (image x right, y down = body right, backward).
std::optional<double> yaw_change(const std::vector<hopnav::PointPair>& pairs) {
  if (pairs.size() < 8) return std::nullopt;
  std::vector<cv::Point2f> a, b;
  for (const auto& p : pairs) {
    a.push_back(p.previous);
    b.push_back(p.current);
  }
  const cv::Mat m = cv::estimateAffinePartial2D(a, b, cv::noArray(), cv::RANSAC, 3.0);
  if (m.empty()) return std::nullopt;
  return -std::atan2(m.at<double>(1, 0), m.at<double>(0, 0));
}

struct Step {
  std::size_t from;         // index of the earlier frame
  double yaw_change;        // rad, from the image
  Eigen::Vector3d camera;   // estimated displacement in the frame of the earlier heading (forward, right, down)
  Eigen::Vector3d motion_field;
  bool has_motion_field = false;
};

// Every consecutive pair that tracks, with its displacement expressed relative
// to the earlier frame's heading (so no absolute heading is needed yet).
std::vector<Step> estimate_steps(const std::string& dir, const std::vector<GpsFrame>& gps) {
  hopnav::TrackerOptions options;
  options.lk_levels = kPyramidLevels;
  hopnav::FeatureTracker tracker(options);
  const hopnav::CameraOptions camera = caliterra_camera();
  std::vector<Step> steps;
  for (std::size_t i = 0; i < gps.size(); ++i) {
    cv::Mat grey = cv::imread(dir + "/frames/" + gps[i].file, cv::IMREAD_GRAYSCALE);
    EXPECT_FALSE(grey.empty()) << gps[i].file;
    const auto pairs = tracker.track(grey);
    if (i == 0) continue;
    const auto dyaw = yaw_change(pairs);
    if (!dyaw || std::abs(*dyaw) > kMaxYawChangeInRun) {
      tracker.reset();
      tracker.track(grey);
      continue;
    }
    hopnav::TranslationInput in;
    in.pairs = &pairs;
    in.camera = camera;
    in.attitude_previous = hopnav::attitude_quaternion(0, 0, 0);
    in.attitude_current = hopnav::attitude_quaternion(0, 0, *dyaw);
    in.dt_s = gps[i].time_s - gps[i - 1].time_s;
    in.body_rates = Eigen::Vector3d(0, 0, *dyaw / in.dt_s);
    in.altitude_m = kHeightAboveGround;
    const auto by_homography = hopnav::translation_by_homography(in);
    if (!by_homography) continue;
    Step step{i - 1, *dyaw, *by_homography, {}, false};
    if (const auto mf = hopnav::translation_by_motion_field(in)) {
      step.motion_field = *mf;
      step.has_motion_field = true;
    }
    steps.push_back(step);
  }
  return steps;
}

cv::Point2d rotate_to_east_north(const Eigen::Vector3d& forward_right, double heading) {
  // NED with heading psi: forward = (cos, sin), right = (-sin, cos) in (north, east).
  const double north = forward_right.x() * std::cos(heading) - forward_right.y() * std::sin(heading);
  const double east = forward_right.x() * std::sin(heading) + forward_right.y() * std::cos(heading);
  return {east, north};
}

struct Run {
  std::size_t first, last;  // step indices, inclusive
};

// Maximal runs of steps between consecutive frames.
std::vector<Run> straight_runs(const std::vector<Step>& steps, std::size_t min_steps) {
  std::vector<Run> runs;
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= steps.size(); ++i) {
    if (i == steps.size() || steps[i].from != steps[i - 1].from + 1) {
      if (i - begin >= min_steps) runs.push_back({begin, i - 1});
      begin = i;
    }
  }
  return runs;
}

struct RunResult {
  double gps_length, estimated_length, end_error;
  std::vector<double> direction_errors_deg;  // per step, against the GPS step
};

// Dead-reckons a run from its first frame, scaled by a height correction, with the GPS course of the run as
// the starting heading and image yaw changes after it; compares with GPS.
RunResult dead_reckon(const std::vector<Step>& steps, const Run& run, const std::vector<GpsFrame>& gps,
                      double scale) {
  const std::size_t a = steps[run.first].from, b = steps[run.last].from + 1;
  const cv::Point2d gps_span = gps[b].east_north - gps[a].east_north;
  // Heading so that the summed estimate points along the GPS span: fixes only
  // the run's course; lengths and the shape inside the run stay independent.
  double heading = 0.0;
  cv::Point2d sum(0, 0);
  for (std::size_t i = run.first; i <= run.last; ++i) {
    sum += rotate_to_east_north(steps[i].camera, heading);
    heading += steps[i].yaw_change;
  }
  const double course_offset = std::atan2(gps_span.x, gps_span.y) - std::atan2(sum.x, sum.y);
  heading = course_offset;
  cv::Point2d position = gps[a].east_north;
  RunResult result{0, 0, 0, {}};
  for (std::size_t i = run.first; i <= run.last; ++i) {
    const cv::Point2d step = scale * rotate_to_east_north(steps[i].camera, heading);
    const cv::Point2d gps_step = gps[steps[i].from + 1].east_north - gps[steps[i].from].east_north;
    position += step;
    heading += steps[i].yaw_change;
    result.estimated_length += cv::norm(step);
    result.gps_length += cv::norm(gps_step);
    if (cv::norm(gps_step) > kMinStepForDirection) {
      const double turn = std::atan2(step.x, step.y) - std::atan2(gps_step.x, gps_step.y);
      result.direction_errors_deg.push_back(std::abs(std::remainder(turn, 2 * M_PI)) * 180 / M_PI);
    }
  }
  result.end_error = cv::norm(position - gps[b].east_north);
  return result;
}

}  // namespace

TEST(RealFrames, CaliterraStepsAgreeWithGps) {
  HOPNAV_REQUIRE_SHARED_DATA();
  const std::string dir = hopnav::test::shared_path("caliterra-frames");
  const auto gps = read_gps(dir);
  ASSERT_EQ(gps.size(), 75u);
  const auto steps = estimate_steps(dir, gps);

  // Step lengths: estimate (at the assumed height) over GPS, per pair.
  std::vector<double> ratios, agreement;
  for (const auto& s : steps) {
    const double gps_step = cv::norm(gps[s.from + 1].east_north - gps[s.from].east_north);
    if (gps_step > 3.0) ratios.push_back(s.camera.head<2>().norm() / gps_step);
    if (s.has_motion_field) agreement.push_back((s.camera - s.motion_field).head<2>().norm());
  }
  const double ratio = hopnav::median(ratios);
  const double ratio_iqr = hopnav::percentile(ratios, 75) - hopnav::percentile(ratios, 25);
  std::printf("%zu of %zu pairs tracked (strip turns excepted); step length / GPS step: median %.3f, IQR %.3f\n",
              steps.size(), gps.size() - 1, ratio, ratio_iqr);
  std::printf("homography vs motion field: median %.2f m, p90 %.2f m over %zu pairs\n", hopnav::median(agreement),
              hopnav::percentile(agreement, 90), agreement.size());
  // Measured: 50 pairs, median 1.18 (the height is nearer 49 m than 58 m,
  // within the NOTES' 40-80 m), IQR 0.67, methods apart by 0.86 m median.
  EXPECT_GE(steps.size(), 45u);
  EXPECT_GT(ratio, 0.85);
  EXPECT_LT(ratio, 1.45);
  EXPECT_LT(ratio_iqr, 0.9);  // GPS noise (5-10 m per fix) on 9 m steps dominates this spread
  ASSERT_GE(agreement.size(), 40u);
  EXPECT_LT(hopnav::median(agreement), 1.5);  // both methods of the paper see the same motion

  // Straight runs (the strips), dead-reckoned from their first frame.
  const auto runs = straight_runs(steps, 5);
  ASSERT_GE(runs.size(), 4u);
  std::vector<double> end_errors_fraction, direction_errors;
  for (const auto& run : runs) {
    // One height for the whole flight, the one the median step implies.
    const RunResult r = dead_reckon(steps, run, gps, 1.0 / ratio);
    std::printf("run of %zu steps from %s: GPS path %.1f m, estimated %.1f m, end point off by %.1f m\n",
                run.last - run.first + 1, gps[steps[run.first].from].file.c_str(), r.gps_length,
                r.estimated_length, r.end_error);
    end_errors_fraction.push_back(r.end_error / r.gps_length);
    direction_errors.insert(direction_errors.end(), r.direction_errors_deg.begin(), r.direction_errors_deg.end());
  }
  std::printf("step direction vs GPS step within runs: median %.1f deg, p90 %.1f deg over %zu steps\n",
              hopnav::median(direction_errors), hopnav::percentile(direction_errors, 90), direction_errors.size());
  // Measured: 5 degrees median, 25 p90 (GPS directions of 9 m steps are
  // themselves good to ~30-40 degrees only); end points 1.4-6.4 m off
  // (3-17 % of the run) except the climb-out (29 %: its height grows, the
  // single height does not).
  EXPECT_LT(hopnav::median(direction_errors), 10.0);
  EXPECT_LT(hopnav::percentile(direction_errors, 90), 40.0);
  EXPECT_LT(hopnav::median(end_errors_fraction), 0.2);
}
