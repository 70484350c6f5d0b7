#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <opencv2/imgcodecs.hpp>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/frame/camera_model.hpp"
#include "hopnav/sim/dataset.hpp"
#include "hopnav/sim/frame_renderer.hpp"
#include "hopnav/sim/photometric.hpp"
#include "hopnav/sim/scenario.hpp"
#include "hopnav/sim/sensors.hpp"
#include "hopnav/sim/simulator.hpp"
#include "hopnav/sim/trajectory.hpp"
#include "support/demo_maps.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kDeg = M_PI / 180.0;

const hopnav::Map& demo_world() { return hopnav::test::demo_map(); }

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string error_of(const json& scenario) {
  try {
    const hopnav::Scenario s = hopnav::Scenario::from_json(scenario, hopnav::test::repo_path("config/scenarios"));
    hopnav::simulate(s, (fs::temp_directory_path() / "hopnav_bad_sim").string(), nullptr);
  } catch (const hopnav::Error& e) {
    return e.what();
  }
  return "";
}

json demo_scenario() { return hopnav::read_json_file(hopnav::test::repo_path("config/scenarios/demo.json")); }

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string str() const { return path_.string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

TEST(SimGeometry, NadirFrameWithoutNoiseEqualsTheWorldCrop) {
  const hopnav::Map& world = demo_world();
  hopnav::CameraOptions cam;
  cam.width = 160, cam.height = 120, cam.fx = cam.fy = 500.0;
  cam.cx = 79, cam.cy = 59;  // on a pixel centre, so frame pixels fall on world pixels
  // One frame pixel = one world pixel (10 m): altitude = f x 10 m.
  const cv::Point2d world_px(400.0, 380.0);
  const hopnav::CameraPose pose{world.pixel_to_local(world_px), cam.fx / world.px_per_m(),
                                hopnav::attitude_quaternion(0, 0, 0)};
  hopnav::FrameRenderer renderer(world);
  const cv::Mat frame = renderer.render(cam, pose);
  const cv::Mat crop = world.grey()(cv::Rect(400 - 79, 380 - 59, 160, 120)).clone();
  cv::Mat diff;
  cv::absdiff(frame, crop, diff);
  double max_diff = 0;
  cv::minMaxLoc(diff, nullptr, &max_diff);
  EXPECT_LT(cv::mean(diff)[0], 0.6);  // interpolation rounding only
  EXPECT_LE(max_diff, 2.0);
}

TEST(SimGeometry, RollAndPitchDisplaceTheViewByAltitudeTimesTangent) {
  hopnav::CameraOptions cam;  // principal point (cx, cy)
  const double h = 80.0;
  const cv::Point2d centre(cam.cx, cam.cy);
  auto principal = [&](double roll, double pitch, double yaw) {
    const hopnav::CameraPose pose{{100.0, 200.0}, h, hopnav::attitude_quaternion(roll, pitch, yaw)};
    return *hopnav::ground_point(cam, pose, centre) - cv::Point2d(100.0, 200.0);  // (east, north)
  };
  const cv::Point2d level = principal(0, 0, 0);
  EXPECT_NEAR(level.x, 0.0, 1e-9);
  EXPECT_NEAR(level.y, 0.0, 1e-9);
  // Nose up while heading north: the belly, and the camera, turn forward: north.
  const cv::Point2d pitched = principal(0, 10 * kDeg, 0);
  EXPECT_NEAR(pitched.x, 0.0, 1e-9);
  EXPECT_NEAR(pitched.y, h * std::tan(10 * kDeg), 1e-9);
  // Right wing down: the camera looks left, west.
  const cv::Point2d rolled = principal(8 * kDeg, 0, 0);
  EXPECT_NEAR(rolled.x, -h * std::tan(8 * kDeg), 1e-9);
  EXPECT_NEAR(rolled.y, 0.0, 1e-9);
  // Heading east, nose up: the camera looks east.
  const cv::Point2d east = principal(0, 10 * kDeg, 90 * kDeg);
  EXPECT_NEAR(east.x, h * std::tan(10 * kDeg), 1e-9);
  EXPECT_NEAR(east.y, 0.0, 1e-9);
  // Image top is the nose: heading north, the top edge's ground lies north.
  const hopnav::CameraPose north{{0.0, 0.0}, h, hopnav::attitude_quaternion(0, 0, 0)};
  EXPECT_GT(hopnav::ground_point(cam, north, {cam.cx, 0.0})->y, 0.0);
  EXPECT_GT(hopnav::ground_point(cam, north, {cam.width - 1.0, cam.cy})->x, 0.0);  // right = east
  // Beyond the horizon there is no ground.
  const hopnav::CameraPose sideways{{0.0, 0.0}, h, hopnav::attitude_quaternion(0, 95 * kDeg, 0)};
  EXPECT_FALSE(hopnav::ground_point(cam, sideways, centre).has_value());
}

TEST(SimSensors, BodyRatesIntegrateBackToTheAttitude) {
  std::vector<hopnav::PoseSample> poses;
  for (int i = 0; i <= 200; ++i) {
    const double t = i * 0.1;
    poses.push_back({t, 0, 0, -80, 0.2 * std::sin(0.7 * t), 0.1 * std::cos(0.4 * t), 0.3 * t});
  }
  const hopnav::Trajectory path(poses);
  hopnav::NoiseOptions noise;  // none
  std::mt19937_64 rng(1);
  const auto imu = hopnav::simulate_imu([&](double t) { return path.attitude_at(t); }, 0.0, 20.0, 50.0, 0.0031,
                                        noise, rng);
  ASSERT_GT(imu.size(), 990u);
  Eigen::Quaterniond q = imu.front().attitude;
  for (size_t k = 0; k + 1 < imu.size(); ++k) {
    const double dt = (imu[k + 1].t_ns - imu[k].t_ns) * 1e-9;
    const Eigen::Vector3d w = 0.5 * (imu[k].body_rates + imu[k + 1].body_rates);  // trapezoid
    q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * dt, w.normalized()))).normalized();
  }
  const double error_deg = Eigen::AngleAxisd(q.conjugate() * imu.back().attitude).angle() / kDeg;
  EXPECT_LT(error_deg, 0.5) << "after 20 s of 17 deg/s yaw";
}

TEST(SimSensors, BiasAndNoiseAreApplied) {
  std::vector<hopnav::PoseSample> poses = {{0, 0, 0, -80, 0, 0, 0}, {10, 0, 0, -80, 0, 0, 0}};
  const hopnav::Trajectory path(poses);
  hopnav::NoiseOptions noise;
  noise.yaw_bias_deg = 2.0;
  noise.altitude_bias_m = 1.5;
  noise.altitude_sigma_m = 0.5;
  std::mt19937_64 rng(3);
  const auto imu = hopnav::simulate_imu([&](double t) { return path.attitude_at(t); }, 0, 10, 50, 0, noise, rng);
  double roll, pitch, yaw;
  hopnav::roll_pitch_yaw(imu[10].attitude, &roll, &pitch, &yaw);
  EXPECT_NEAR(yaw, 2.0 * kDeg, 1e-9);
  const auto alt = hopnav::simulate_altitude([](double) { return 80.0; }, 0, 10, 20, 0, noise, rng);
  double mean = 0;
  for (const auto& a : alt) mean += a.altitude_m / static_cast<double>(alt.size());
  EXPECT_NEAR(mean, 81.5, 0.15);
}

TEST(SimPhotometric, ColourShiftTintsColourFramesPerSegment) {
  hopnav::NoiseOptions noise;
  noise.colour_shift = 0.2;
  noise.segment_s = 10.0;
  std::mt19937_64 rng(5);
  const hopnav::PhotometricModel model(noise, 0.0, 100.0, rng);
  const cv::Mat grey_bgr(40, 40, CV_8UC3, cv::Scalar(120, 120, 120));
  const cv::Scalar at0 = cv::mean(model.apply(grey_bgr, 0.0, rng));
  const cv::Scalar at50 = cv::mean(model.apply(grey_bgr, 50.0, rng));
  EXPECT_GT(std::abs(at0[0] - at0[2]), 1.0);  // channels no longer equal
  EXPECT_NE(at0, at50);                       // and drifting along the flight
  const cv::Scalar gains = model.colour_gains_at(55.0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_GE(gains[c], 0.8);
    EXPECT_LE(gains[c], 1.2);
  }
  hopnav::NoiseOptions none;
  const hopnav::PhotometricModel plain(none, 0.0, 100.0, rng);
  const cv::Mat out = plain.apply(grey_bgr, 10.0, rng);
  EXPECT_EQ(cv::norm(out, grey_bgr, cv::NORM_INF), 0.0);
}

TEST(SimTrajectory, InterpolatesSmoothlyAndSlerpsAttitude) {
  const hopnav::Trajectory path({{0, 0, 0, -80, 0, 0, 0}, {1, 10, 0, -80, 0, 0, 0.4}, {2, 20, 0, -80, 0, 0, 0.8},
                                 {3, 30, 0, -80, 0, 0, 1.2}});
  const hopnav::PoseSample p = path.at(1.5);
  EXPECT_NEAR(p.north, 15.0, 1e-9);  // Catmull-Rom reproduces a straight, even line
  EXPECT_NEAR(p.yaw, 0.6, 1e-9);
  EXPECT_THROW(hopnav::Trajectory({{0, 0, 0, 0, 0, 0, 0}, {0, 1, 0, 0, 0, 0, 0}}), hopnav::Error);
}

TEST(SimDataset, DemoScenarioWritesAReadableDataset) {
  TempDir dir("hopnav_sim_demo");
  const hopnav::Scenario s = hopnav::Scenario::load(hopnav::test::repo_path("config/scenarios/demo.json"));
  EXPECT_EQ(s.name, "demo");
  const hopnav::SimulationSummary summary = hopnav::simulate(s, dir.str(), nullptr);
  EXPECT_GT(summary.frames, 50);
  EXPECT_LE(summary.frames, 150);

  const hopnav::Dataset d = hopnav::read_dataset(dir.str());
  EXPECT_EQ(d.meta["name"], "demo");
  EXPECT_EQ(static_cast<int>(d.frames.size()), summary.frames);
  EXPECT_EQ(d.groundtruth.size(), d.frames.size());
  // IMU at 50 Hz and altitude at 20 Hz over the flight, on clocks offset from the camera's.
  EXPECT_NEAR(static_cast<double>(d.imu.size()), summary.duration_s * 50.0, 2.0);
  EXPECT_NEAR(static_cast<double>(d.altitude.size()), summary.duration_s * 20.0, 2.0);
  std::set<std::int64_t> frame_times;
  for (const auto& f : d.frames) frame_times.insert(f.t_ns);
  for (const auto& s : d.imu) EXPECT_EQ(frame_times.count(s.t_ns), 0u);
  for (const auto& a : d.altitude) EXPECT_EQ(frame_times.count(a.t_ns), 0u);
  // Frames exist, have the camera's size, and ground truth lies on the map.
  const cv::Mat first = cv::imread(d.frame_path(d.frames.front()), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(first.cols, 640);
  EXPECT_EQ(first.rows, 480);
  EXPECT_EQ(first.type(), CV_8UC1);
  const int w = d.meta["map"]["grid"]["width"], h = d.meta["map"]["grid"]["height"];
  for (const auto& g : d.groundtruth) {
    EXPECT_GT(g.map_x_px, 0);
    EXPECT_LT(g.map_x_px, w);
    EXPECT_GT(g.map_y_px, 0);
    EXPECT_LT(g.map_y_px, h);
    EXPECT_NEAR(g.alt_m, 2000.0, 1e-6);
  }
  EXPECT_EQ(d.meta["scenario"]["name"], "demo");
  EXPECT_TRUE(d.meta["placement"].contains("rotation_deg"));
}

TEST(SimDataset, SameSeedSameBytesOtherSeedOtherNoise) {
  json j = demo_scenario();
  j["max_frames"] = 12;
  const hopnav::Scenario s = hopnav::Scenario::from_json(j, hopnav::test::repo_path("config/scenarios"));
  TempDir a("hopnav_sim_a"), b("hopnav_sim_b"), c("hopnav_sim_c");
  hopnav::simulate(s, a.str(), nullptr);
  hopnav::simulate(s, b.str(), nullptr);
  for (const char* f : {"cam0/data.csv", "imu0/data.csv", "alt0/data.csv", "groundtruth/data.csv", "meta.json"}) {
    EXPECT_EQ(read_file(a.path() / f), read_file(b.path() / f)) << f;
  }
  const hopnav::Dataset da = hopnav::read_dataset(a.str());
  for (const auto& f : da.frames) {
    EXPECT_EQ(read_file(a.path() / "cam0/data" / f.filename), read_file(b.path() / "cam0/data" / f.filename));
  }
  hopnav::Scenario other = s;
  other.seed = 2;
  hopnav::simulate(other, c.str(), nullptr);
  EXPECT_NE(read_file(a.path() / "imu0/data.csv"), read_file(c.path() / "imu0/data.csv"));
  EXPECT_EQ(read_file(a.path() / "groundtruth/data.csv"), read_file(c.path() / "groundtruth/data.csv"));
}

TEST(SimScenario, BadFilesAreRejectedNamingTheProblem) {
  json unknown = demo_scenario();
  unknown["noise"]["sigma"] = 1.0;
  EXPECT_NE(error_of(unknown).find("'noise.sigma'"), std::string::npos) << error_of(unknown);
  json missing = demo_scenario();
  missing["map"]["rasters"] = {"../../data/demo/nope.tif"};
  EXPECT_NE(error_of(missing).find("nope.tif"), std::string::npos) << error_of(missing);
  json too_high = demo_scenario();
  too_high["trajectory"]["altitude_m"] = 9000;  // a footprint larger than the imagery
  EXPECT_NE(error_of(too_high).find("does not fit"), std::string::npos) << error_of(too_high);
  json no_log = demo_scenario();
  no_log["trajectory"] = {{"kind", "log"}, {"file", "nowhere.txt"}};
  EXPECT_NE(error_of(no_log).find("nowhere.txt"), std::string::npos) << error_of(no_log);
  json bad_range = demo_scenario();
  bad_range["noise"]["gain"] = {1.2, 0.8};
  EXPECT_NE(error_of(bad_range).find("'noise.gain'"), std::string::npos) << error_of(bad_range);
  json no_name = demo_scenario();
  no_name.erase("name");
  EXPECT_NE(error_of(no_name).find("'name'"), std::string::npos);
}

TEST(SimScenario, LogWithAMalformedLineNamesTheLine) {
  TempDir dir("hopnav_sim_log");
  fs::create_directories(dir.path());
  std::ofstream(dir.path() / "log.txt") << "# t2 index N E D roll pitch yaw lat lon\n"
                                        << "1.0 1 0 0 -20 0 0 0 52 5\n"
                                        << "1.2 2 0 0 -20 zero 0 0 52 5\n";
  hopnav::TrajectoryOptions o;
  o.file = (dir.path() / "log.txt").string();
  try {
    hopnav::load_imav_log(o);
    FAIL();
  } catch (const hopnav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

TEST(SimDataset, MalformedTablesAreRejected) {
  TempDir dir("hopnav_sim_bad");
  hopnav::prepare_dataset_folder(dir.str());
  std::ofstream(dir.path() / "meta.json") << "{}";
  std::ofstream(dir.path() / "cam0/data.csv") << "#t_ns,filename\n5,5.png\n3,3.png\n";
  std::ofstream(dir.path() / "imu0/data.csv") << "#t_ns,qw,qx,qy,qz,wx,wy,wz\n";
  std::ofstream(dir.path() / "alt0/data.csv") << "#t_ns,altitude_m\n";
  std::ofstream(dir.path() / "groundtruth/data.csv") << "#t_ns,lat,lon,alt_m,roll,pitch,yaw,map_x_px,map_y_px\n";
  try {
    hopnav::read_dataset(dir.str());
    FAIL();
  } catch (const hopnav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cam0/data.csv' line 3"), std::string::npos) << e.what();
  }
  std::ofstream(dir.path() / "cam0/data.csv") << "#t_ns,filename\n5,5.png\n";
  std::ofstream(dir.path() / "alt0/data.csv") << "#t_ns,altitude_m\n7,nan\n";
  EXPECT_THROW(hopnav::read_dataset(dir.str()), hopnav::Error);
  std::ofstream(dir.path() / "alt0/data.csv") << "#t,alt\n";
  EXPECT_THROW(hopnav::read_dataset(dir.str()), hopnav::Error);
}
