// The simulator's error sources (issue: flights as hard as real ones): each
// is present with the size asked.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/core/statistics.hpp"
#include "hopnav/eval/evaluator.hpp"
#include "hopnav/geo/terrain_io.hpp"
#include "hopnav/sim/canopy.hpp"
#include "hopnav/sim/dataset.hpp"
#include "hopnav/sim/frame_renderer.hpp"
#include "hopnav/sim/frame_timing.hpp"
#include "hopnav/sim/motion_blur.hpp"
#include "hopnav/sim/photometric.hpp"
#include "hopnav/sim/scenario.hpp"
#include "hopnav/sim/sensors.hpp"
#include "hopnav/sim/simulator.hpp"
#include "hopnav/sim/synthetic_terrain.hpp"
#include "hopnav/sim/trajectory.hpp"
#include "support/demo_dataset.hpp"
#include "support/demo_maps.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kDeg = M_PI / 180.0;

// A 2 km square at 1 px/m: dark west of east = 0, bright east of it.
const hopnav::Map& edge_world() {
  static const hopnav::Map world = [] {
    hopnav::MapGrid g;
    g.centre = {47.5, 19.0};
    g.px_per_m = 1.0;
    g.width = g.height = 2000;
    g.origin_east = -1000.0, g.origin_north = 1000.0;
    cv::Mat grey(g.height, g.width, CV_8U, cv::Scalar(50));
    grey(cv::Rect(1000, 0, 1000, 2000)).setTo(200);
    return hopnav::Map(g, grey, cv::Mat(g.height, g.width, CV_8U, cv::Scalar(255)), {"edge"});
  }();
  return world;
}

hopnav::CameraOptions small_camera() {
  hopnav::CameraOptions c;
  c.width = 160, c.height = 120, c.fx = c.fy = 200.0, c.cx = 79.5, c.cy = 59.5;
  return c;
}

// Sub-pixel column where a row crosses the middle grey level (125).
double edge_column(const cv::Mat& frame, int row) {
  const uchar* p = frame.ptr<uchar>(row);
  for (int u = 1; u < frame.cols; ++u) {
    if (p[u - 1] < 125 && p[u] >= 125) return u - 1 + (125.0 - p[u - 1]) / (p[u] - p[u - 1]);
  }
  return NAN;
}

// Columns between 10 % and 90 % of the step on a row.
double edge_width(const cv::Mat& frame, int row) {
  const uchar* p = frame.ptr<uchar>(row);
  auto crossing = [&](double level) {
    for (int u = 1; u < frame.cols; ++u) {
      if (p[u - 1] < level && p[u] >= level) return u - 1 + (level - p[u - 1]) / (p[u] - p[u - 1]);
    }
    return std::nan("");
  };
  return crossing(50 + 0.9 * 150) - crossing(50 + 0.1 * 150);
}

// Heading north at 100 m, moving east at `speed` m/s, over the edge.
hopnav::PoseAt moving_east(double speed) {
  return [speed](double dt) {
    return hopnav::CameraPose{{speed * dt, 0.0}, 100.0, hopnav::attitude_quaternion(0, 0, 0)};
  };
}

// Root mean square about 0 (the errors' spread: each is zero-mean).
double rms(const std::vector<double>& v) {
  double sum2 = 0;
  for (double x : v) sum2 += x * x;
  return std::sqrt(sum2 / static_cast<double>(v.size()));
}

double ncc(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat r;
  cv::matchTemplate(a, b, r, cv::TM_CCOEFF_NORMED);
  return r.at<float>(0, 0);
}

}  // namespace

TEST(SimRealism, RollingShutterSkewsAVerticalEdgeByRowDelayTimesImageSpeed) {
  hopnav::FrameRenderer renderer(edge_world());
  const hopnav::CameraOptions cam = small_camera();
  hopnav::RenderEffects fx;
  fx.line_delay_s = 1e-3;
  const cv::Mat frame = renderer.render(cam, moving_east(20.0), fx);
  // Row r is exposed (r - 59.5) ms after the stamp; the camera moves 20 m/s,
  // 2 px per m at 100 m: the edge moves 0.04 px per row, westward in the image.
  const double skew = edge_column(frame, 110) - edge_column(frame, 10);
  EXPECT_NEAR(skew, -20.0 * 100 * 1e-3 * cam.fx / 100.0, 0.2);
  // Without it the edge is straight.
  const cv::Mat global = renderer.render(cam, moving_east(20.0), hopnav::RenderEffects{});
  EXPECT_NEAR(edge_column(global, 110) - edge_column(global, 10), 0.0, 0.05);
}

TEST(SimRealism, MotionBlurSpreadsAnEdgeOverTheExposuresImageMotion) {
  hopnav::FrameRenderer renderer(edge_world());
  const hopnav::CameraOptions cam = small_camera();
  const hopnav::PoseAt pose = moving_east(20.0);
  // 100 ms at 20 m/s is 2 m: 4 px at 2 px/m, the scene moving west.
  const cv::Point2d motion = hopnav::FrameRenderer::image_motion(cam, pose, 0.1, nullptr);
  EXPECT_NEAR(motion.x, -4.0, 1e-6);
  EXPECT_NEAR(motion.y, 0.0, 1e-6);
  const cv::Mat sharp = renderer.render(cam, pose(0.0));
  const cv::Mat blurred = hopnav::motion_blur(sharp, motion);
  // The world's 1 m step is a 2-px ramp in the frame (10-90 %: 1.6 px, 2.2
  // with the interpolation); smeared by a 4-px box it rises over ~3.7 px.
  EXPECT_LT(edge_width(sharp, 60), 2.5);
  EXPECT_NEAR(edge_width(blurred, 60), 3.7, 0.5);
  // Below half a pixel nothing changes.
  EXPECT_EQ(cv::norm(hopnav::motion_blur(sharp, {0.3, 0.0}), sharp, cv::NORM_INF), 0.0);
}

TEST(SimRealism, LensDistortionIsUndoneByTheCalibrationHandedOn) {
  // The paper's own camera calibration (IMAV 2014): strong barrel distortion.
  const std::vector<double> distortion = {-0.34976, 0.13707, 0.00064, -0.00018, 0.0};
  const hopnav::Map& world = hopnav::test::demo_world();
  hopnav::CameraOptions cam;  // 640 x 480
  const hopnav::CameraPose pose{world.pixel_to_local({400.0, 380.0}), 2000.0, hopnav::attitude_quaternion(0, 0, 0.3)};
  hopnav::FrameRenderer renderer(world);
  const cv::Mat ideal = renderer.render(cam, pose);
  hopnav::RenderEffects fx;
  fx.distortion = distortion;
  const cv::Mat distorted = renderer.render(cam, [&](double) { return pose; }, fx);
  cv::Mat undistorted;
  const cv::Matx33d k(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  cv::undistort(distorted, undistorted, k, distortion);
  const cv::Rect inner(120, 90, 400, 300);
  EXPECT_GT(ncc(undistorted(inner), ideal(inner)), 0.97);
  EXPECT_LT(ncc(distorted(inner), ideal(inner)), 0.8);  // the distortion is there
}

TEST(SimRealism, TerrainRaisesTheGroundUnderTheCamera) {
  const hopnav::Map& world = hopnav::test::demo_world();
  hopnav::CameraOptions cam;
  const hopnav::MapGrid tg = hopnav::terrain_grid(world.grid(), 0.05);
  const hopnav::Terrain plateau(tg, cv::Mat(tg.height, tg.width, CV_32F, cv::Scalar(300.0F)));
  const cv::Point2d en = world.pixel_to_local({400.0, 380.0});
  const auto q = hopnav::attitude_quaternion(2 * kDeg, -3 * kDeg, 0.5);
  hopnav::FrameRenderer renderer(world);
  hopnav::RenderEffects fx;
  fx.terrain = &plateau;
  // 2000 m above the zero over a 300 m plateau is 1700 m above its ground.
  const cv::Mat over_terrain = renderer.render(cam, [&](double) { return hopnav::CameraPose{en, 2000.0, q}; }, fx);
  const cv::Mat flat = renderer.render(cam, hopnav::CameraPose{en, 1700.0, q});
  cv::Mat diff;
  cv::absdiff(over_terrain, flat, diff);
  EXPECT_LT(cv::mean(diff)[0], 1.0);
  EXPECT_GT(ncc(over_terrain, renderer.render(cam, hopnav::CameraPose{en, 2000.0, q})), -2.0);  // renders
}

namespace {
// 200 m of pale dry grass at 1 px/m in colour, with a dark green 10 m wood
// whose middle lies 10 m east of the origin.
hopnav::Map wood_world() {
  hopnav::MapGrid g;
  g.centre = {47.5, 19.0};
  g.px_per_m = 1.0;
  g.width = g.height = 200;
  g.origin_east = -100.0, g.origin_north = 100.0;
  cv::Mat colour(g.height, g.width, CV_8UC3, cv::Scalar(120, 170, 190));  // BGR
  colour(cv::Rect(105, 95, 10, 10)).setTo(cv::Scalar(40, 80, 50));
  cv::Mat grey;
  cv::cvtColor(colour, grey, cv::COLOR_BGR2GRAY);
  hopnav::Map world(g, grey, cv::Mat(g.height, g.width, CV_8U, cv::Scalar(255)), {"wood"});
  world.set_colour(colour);
  return world;
}

// The columns' mean of the frame's pixels darker than the grass: where the wood is seen.
double dark_column(const cv::Mat& frame) {
  cv::Mat grey;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  const cv::Moments m = cv::moments(grey < 100, true);
  return m.m00 > 0 ? m.m10 / m.m00 : NAN;
}
}  // namespace

// Trees stand up: the wood (10 m high) seen from 50 m, 10 m to the side. Its
// crowns are rounded, so where its colour ends they are half as high: the
// dark pixels' middle lies f * 10 / (50 - 5) from the principal point, not
// f * 10 / 50 as on flat ground.
TEST(SimRealism, CanopyStandsTheDarkGreenWoodUpAndTheFramesSeeItsCrowns) {
  const hopnav::Map world = wood_world();
  hopnav::CanopyOptions wood;
  wood.height_m = 10.0;
  wood.share = 0.05;  // the wood is 0.25 % of the area: the darkest 5 % holds it, not the grass
  wood.smooth_m = 1.0;
  const cv::Mat canopy = hopnav::canopy_heights(world, world.grid(), wood);
  EXPECT_NEAR(canopy.at<float>(100, 110), 10.0, 0.1);  // the wood's middle
  EXPECT_NEAR(canopy.at<float>(100, 60), 0.0, 1e-6);   // the grass
  EXPECT_NEAR(hopnav::canopy_cover(canopy, wood.height_m), 0.0025, 0.0005);
  const hopnav::Terrain surface = hopnav::surface_with_canopy(nullptr, world.grid(), canopy);

  hopnav::CameraOptions cam = small_camera();
  const hopnav::CameraPose above{{0.0, 0.0}, 50.0, hopnav::attitude_quaternion(0, 0, 0)};
  hopnav::FrameRenderer renderer(world);
  hopnav::RenderEffects with_trees;
  with_trees.terrain = &surface;
  const cv::Mat flat = renderer.render(cam, above);
  const cv::Mat standing = renderer.render(cam, [&](double) { return above; }, with_trees);
  // Heading north, east is the image's right: camera x = body right.
  EXPECT_NEAR(dark_column(flat) - cam.cx, cam.fx * 10.0 / 50.0, 1.0);
  EXPECT_NEAR(dark_column(standing) - cam.cx, cam.fx * 10.0 / 45.0, 1.0);
}

// The canopy takes the imagery's colour: a grey world has none to take.
TEST(SimRealism, CanopyNeedsColourImagery) {
  hopnav::CanopyOptions wood;
  wood.height_m = 10.0;
  wood.share = 0.3;
  EXPECT_THROW(hopnav::canopy_heights(edge_world(), edge_world().grid(), wood), hopnav::Error);
}

TEST(SimRealism, SyntheticReliefSpansTheReliefAskedAndFollowsTheSeed) {
  hopnav::MapGrid g = hopnav::test::demo_map().grid();
  g = hopnav::terrain_grid(g, 0.05);
  hopnav::TerrainOptions o;
  o.relief_m = 80.0;
  o.wavelength_m = 3000.0;
  std::mt19937_64 a(7), b(7), c(8);
  const hopnav::Terrain ta = hopnav::synthetic_terrain(g, o, a), tb = hopnav::synthetic_terrain(g, o, b);
  const hopnav::Terrain tc = hopnav::synthetic_terrain(g, o, c);
  EXPECT_NEAR(ta.lowest(), 0.0, 1e-3);
  EXPECT_NEAR(ta.highest(), 80.0, 1e-3);
  EXPECT_EQ(cv::norm(ta.heights(), tb.heights(), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(ta.heights(), tc.heights(), cv::NORM_INF), 5.0);
  // Hills, not noise: neighbouring posts (20 m apart) differ by far less than the relief.
  cv::Mat dx;
  cv::absdiff(ta.heights().colRange(1, g.width), ta.heights().colRange(0, g.width - 1), dx);
  EXPECT_LT(cv::mean(dx)[0], 2.0);
}

TEST(SimRealism, TerrainRoundTripsThroughAGeoTiff) {
  const hopnav::MapGrid g = hopnav::terrain_grid(hopnav::test::demo_map().grid(), 0.05);
  hopnav::TerrainOptions o;
  o.relief_m = 120.0;
  std::mt19937_64 rng(3);
  const hopnav::Terrain t = hopnav::synthetic_terrain(g, o, rng);
  const fs::path file = fs::temp_directory_path() / ("hopnav_terrain_" + std::to_string(::getpid()) + ".tif");
  hopnav::write_terrain_geotiff(t, file.string());
  const hopnav::Terrain back = hopnav::load_terrain(file.string(), g);
  EXPECT_LT(cv::norm(back.heights(), t.heights(), cv::NORM_INF), 1e-3);
  // A box mean is the integral image's; a point is bilinear between posts.
  const cv::Point2d en(g.origin_east + 1000.0, g.origin_north - 1500.0);
  EXPECT_NEAR(back.height_at(en), t.height_at(en), 1e-3);
  EXPECT_NEAR(back.mean_around(en, 0.0), t.height_at(en), 0.5 * t.relief_around(en, 20.0) + 1e-3);
  fs::remove(file);
  EXPECT_THROW(hopnav::load_terrain(file.string(), g), hopnav::Error);
}

TEST(SimRealism, BarometerDriftsAsARandomWalkOfTheSizeAsked) {
  hopnav::NoiseOptions n;
  n.altitude_walk_m_per_sqrt_s = 0.1;
  std::vector<double> ends;
  for (unsigned seed = 0; seed < 300; ++seed) {
    std::mt19937_64 rng(seed);
    const auto s = hopnav::simulate_altitude([](double) { return 50.0; }, 0.0, 400.0, 10.0, 0.0, n, rng);
    EXPECT_EQ(s.front().altitude_m, 50.0);  // zeroed at the start
    ends.push_back(s.back().altitude_m - 50.0);
  }
  // 0.1 m/sqrt(s) over 400 s: 2 m, to the 300 runs' sampling error.
  EXPECT_NEAR(rms(ends), 2.0, 0.25);
}

TEST(SimRealism, GyroBiasStartsAndWalksAsAsked) {
  hopnav::NoiseOptions n;
  n.gyro_bias_dps = 0.2;
  n.gyro_bias_walk_dps_per_sqrt_s = 0.01;
  const hopnav::AttitudeAt level = [](double) { return Eigen::Quaterniond::Identity(); };
  std::vector<double> start, walked;
  for (unsigned seed = 0; seed < 200; ++seed) {
    std::mt19937_64 rng(seed);
    const auto s = hopnav::simulate_imu(level, 0.0, 400.0, 20.0, 0.0, n, rng);
    start.push_back(s.front().body_rates.z() / kDeg);
    walked.push_back((s.back().body_rates.z() - s.front().body_rates.z()) / kDeg);
  }
  EXPECT_NEAR(rms(start), 0.2, 0.03);
  EXPECT_NEAR(rms(walked), 0.01 * std::sqrt(400.0), 0.03);  // 0.2 deg/s after 400 s
}

TEST(SimRealism, AhrsHeadingErrorWandersWithTheSpreadAndTimeAsked) {
  hopnav::NoiseOptions n;
  n.heading_error_deg = 2.0;
  n.tilt_error_deg = 0.5;
  n.attitude_error_tau_s = 30.0;
  std::mt19937_64 rng(11);
  const auto truth = hopnav::attitude_quaternion(0, 0, 0.4);
  const auto s = hopnav::simulate_imu([&](double) { return truth; }, 0.0, 12000.0, 5.0, 0.0, n, rng);
  std::vector<double> yaw, roll;
  for (const auto& x : s) {
    double r, p, y;
    hopnav::roll_pitch_yaw(x.attitude, &r, &p, &y);
    yaw.push_back((y - 0.4) / kDeg);
    roll.push_back(r / kDeg);
  }
  EXPECT_NEAR(rms(yaw), 2.0, 0.35);  // yaw worst ...
  EXPECT_NEAR(rms(roll), 0.5, 0.1);  // ... tilt a quarter of it
  // Correlated over tau: the autocorrelation at one tau is about 1/e.
  const size_t lag = 150;  // 30 s at 5 Hz
  double c0 = 0, c1 = 0;
  for (size_t i = 0; i + lag < yaw.size(); ++i) c0 += yaw[i] * yaw[i], c1 += yaw[i] * yaw[i + lag];
  EXPECT_NEAR(c1 / c0, std::exp(-1.0), 0.15);
}

TEST(SimRealism, FramesAreOffsetJitteredAndDroppedAsAsked) {
  hopnav::NoiseOptions n;
  n.camera_time_offset_ms = 15.0;
  n.frame_jitter_ms = 3.0;
  n.frame_drop_rate = 0.05;
  std::mt19937_64 rng(5);
  const auto t = hopnav::frame_times(100.0, 2100.0, 5.0, 0, n, rng);
  const double nominal = 2000.0 * 5.0 + 1;
  EXPECT_NEAR(t.size() / nominal, 0.95, 0.01);
  double sum2 = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    EXPECT_NEAR(t[k].stamp_s - t[k].capture_s, 0.015, 1e-12);
    const double jitter = t[k].capture_s - (100.0 + std::round((t[k].capture_s - 100.0) * 5.0) / 5.0);
    sum2 += jitter * jitter;
    if (k > 0) {
      EXPECT_GT(t[k].capture_s, t[k - 1].capture_s);
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / t.size()), 0.003, 0.0003);
  // The clean profile: the nominal times, stamped as captured.
  const auto clean = hopnav::frame_times(100.0, 110.0, 5.0, 0, hopnav::NoiseOptions{}, rng);
  ASSERT_EQ(clean.size(), 51u);
  EXPECT_DOUBLE_EQ(clean[7].capture_s, 101.4);
  EXPECT_DOUBLE_EQ(clean[7].stamp_s, 101.4);
}

TEST(SimRealism, AutoExposureStepsAtTheIntervalAskedByTheStepAsked) {
  hopnav::NoiseOptions n;
  n.exposure_step_ev = 1.0 / 3.0;
  n.exposure_step_interval_s = 30.0;
  std::mt19937_64 rng(2);
  const hopnav::PhotometricModel m(n, 0.0, 6000.0, rng);
  const auto& steps = m.exposure_steps();
  EXPECT_NEAR(static_cast<double>(steps.size()), 200.0, 45.0);  // Poisson: 200 +- 14
  EXPECT_DOUBLE_EQ(m.exposure_at(steps.front().first - 1e-6), 1.0);
  double previous = 1.0;
  for (const auto& [t, factor] : steps) {
    const double ev = std::log2(factor / previous);
    EXPECT_NEAR(std::abs(ev), 1.0 / 3.0, 1e-9);
    EXPECT_LE(std::abs(std::log2(factor)), 2.0 / 3.0 + 1e-9);
    EXPECT_DOUBLE_EQ(m.exposure_at(t), factor);
    previous = factor;
  }
}

TEST(SimRealism, RealisticProfileSetsEveryErrorAndKeysOverrideIt) {
  const hopnav::NoiseOptions clean = hopnav::noise_profile("clean");
  EXPECT_EQ(clean.heading_error_deg, 0.0);
  EXPECT_EQ(clean.line_delay_us, 0.0);
  const hopnav::NoiseOptions r = hopnav::noise_profile("realistic");
  EXPECT_GT(r.heading_error_deg, r.tilt_error_deg);  // yaw worst
  EXPECT_GT(r.altitude_walk_m_per_sqrt_s, 0.0);
  EXPECT_GT(r.line_delay_us, 0.0);
  EXPECT_GT(r.frame_drop_rate, 0.0);
  EXPECT_THROW(hopnav::noise_profile("harsh"), hopnav::Error);
  nlohmann::json j = {{"name", "x"},
                      {"map", {{"rasters", {"a.png"}}}},
                      {"trajectory", {{"file", "log.txt"}}},
                      {"noise", {{"profile", "realistic"}, {"heading_error_deg", 5.0}}},
                      {"terrain", {{"relief_m", 60.0}}}};
  const hopnav::Scenario s = hopnav::Scenario::from_json(j, "/tmp");
  EXPECT_EQ(s.noise.heading_error_deg, 5.0);
  EXPECT_EQ(s.noise.line_delay_us, r.line_delay_us);
  EXPECT_TRUE(s.terrain.ground_enabled());
  EXPECT_EQ(hopnav::Scenario::from_json(s.to_json(), "/tmp").noise.heading_error_deg, 5.0);
  EXPECT_FALSE(s.terrain.canopy.enabled());
  j["terrain"]["canopy"] = {{"height_m", 7.0}, {"share", 0.35}};
  const hopnav::Scenario wooded = hopnav::Scenario::from_json(j, "/tmp");
  EXPECT_TRUE(wooded.terrain.canopy.enabled());
  EXPECT_EQ(hopnav::Scenario::from_json(wooded.to_json(), "/tmp").terrain.canopy.share, 0.35);
  j["terrain"]["canopy"]["share"] = 1.5;
  EXPECT_THROW(hopnav::Scenario::from_json(j, "/tmp"), hopnav::Error);
  j["terrain"].erase("canopy");
  j["terrain"]["hills"] = 3;
  EXPECT_THROW(hopnav::Scenario::from_json(j, "/tmp"), hopnav::Error);
}

// The demo flight with every error on and 300 m of synthetic hills: still one
// set of bytes per seed, the terrain handed on as a DEM, the barometer zeroed
// over the first frame's ground, and hop-eval's drift figures from the truth.
TEST(SimRealism, RealisticFlightOverTerrainIsDeterministicAndHandsItsGroundOn) {
  nlohmann::json j = hopnav::read_json_file(hopnav::test::repo_path("config/scenarios/demo.json"));
  j["max_frames"] = 10;
  j["noise"] = {{"profile", "realistic"}};
  j["camera"]["distortion"] = {-0.34976, 0.13707, 0.00064, -0.00018, 0.0};
  j["terrain"] = {{"relief_m", 300.0}, {"wavelength_m", 6000.0}, {"px_per_m", 0.02}};
  const hopnav::Scenario s = hopnav::Scenario::from_json(j, hopnav::test::repo_path("config/scenarios"));
  const fs::path a = fs::temp_directory_path() / ("hopnav_real_a_" + std::to_string(::getpid()));
  const fs::path b = fs::temp_directory_path() / ("hopnav_real_b_" + std::to_string(::getpid()));
  hopnav::simulate(s, a.string(), nullptr);
  hopnav::simulate(s, b.string(), nullptr);
  const hopnav::Dataset da = hopnav::read_dataset(a.string()), db = hopnav::read_dataset(b.string());
  ASSERT_EQ(da.frames.size(), db.frames.size());
  for (size_t k = 0; k < da.frames.size(); ++k) {
    EXPECT_EQ(cv::norm(cv::imread(da.frame_path(da.frames[k]), cv::IMREAD_UNCHANGED),
                       cv::imread(db.frame_path(db.frames[k]), cv::IMREAD_UNCHANGED), cv::NORM_INF), 0.0);
  }
  EXPECT_EQ(da.meta.dump(), db.meta.dump());
  // Handed on: the lens and the ground.
  EXPECT_EQ(da.meta["camera"]["distortion"].size(), 5u);
  ASSERT_TRUE(da.meta["terrain"].is_object());
  EXPECT_TRUE(da.meta["terrain"]["synthetic"].get<bool>());
  EXPECT_NEAR(da.meta["terrain"]["relief_m"].get<double>(), 300.0, 1e-3);
  const hopnav::Map map = hopnav::dataset_map(da);
  const hopnav::Terrain ground = hopnav::load_terrain(a.string() + "/terrain.tif", hopnav::terrain_grid(map.grid(), 0.02));
  // The barometer reads 0 over the first frame's ground: its first reading is
  // that frame's true height above the ground, to the noise (0.3 m).
  const hopnav::GroundTruthRecord& g0 = da.groundtruth.front();
  const double zero = da.meta["terrain"]["altitude_zero_m"].get<double>();
  EXPECT_NEAR(ground.height_at(map.pixel_to_local({g0.map_x_px, g0.map_y_px})), zero, 1.0);
  EXPECT_NEAR(da.altitude.front().altitude_m, g0.alt_m, 1.5);
  // The vehicle flies 2000 m above the highest ground: higher above the rest.
  for (const auto& g : da.groundtruth) {
    EXPECT_GE(g.alt_m, 2000.0 - 1e-6);
    EXPECT_LE(g.alt_m, 2300.0 + 1e-6);
  }
  // Frames come late by the camera's offset: stamps are not on the 2 s grid.
  EXPECT_NE((da.frames[1].t_ns - da.frames[0].t_ns) % 1000000, 0);
  const hopnav::MethodReport flow = hopnav::run_method("of_only", da, map, hopnav::HopConfig::from_preset("hopnav"), nullptr);
  ASSERT_GT(flow.scored, 3);
  EXPECT_GT(flow.path_length_m, 500.0);
  EXPECT_NEAR(flow.drift_percent, 100.0 * flow.rmse_m / flow.path_length_m, 1e-9);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(SimRealism, HopWithTheDatasetsDemNeedsADatasetRenderedOverTerrain) {
  const hopnav::Dataset& flat = hopnav::test::demo_dataset();
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  EXPECT_TRUE(hopnav::method_config("hop", flat, config).map.dem.empty());
  try {
    hopnav::method_config("hop_dem", flat, config);
    FAIL() << "hop_dem ran on a flat dataset";
  } catch (const hopnav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("terrain"), std::string::npos) << e.what();
  }
}
