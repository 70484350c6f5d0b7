#include "hopnav/sim/simulator.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/sim/dataset.hpp"
#include "hopnav/sim/frame_renderer.hpp"
#include "hopnav/sim/photometric.hpp"
#include "hopnav/sim/placement.hpp"

namespace hopnav {
namespace {
// Sensor clocks are offset from the camera's so no timestamps coincide.
constexpr double kImuPhaseS = 0.0031;
constexpr double kAltitudePhaseS = 0.0073;
// Lawnmower: shrink the area by this fraction per side until the path fits.
constexpr double kLawnmowerShrink = 0.03;

// Where map and world both have data, on the map's grid.
cv::Mat common_valid(const Map& map, const Map& world) {
  cv::Mat world_on_map;
  cv::resize(world.valid(), world_on_map, map.valid().size(), 0, 0, cv::INTER_AREA);
  return map.valid() & (world_on_map == 255);
}

std::vector<PoseSample> lawnmower_for(const Map& map, const cv::Mat& valid, const Scenario& s, double shrink,
                                      cv::Point2d* origin_local) {
  const cv::Rect box = cv::boundingRect(valid);
  const double ppm = map.px_per_m();
  const double half_w = s.trajectory.altitude_m * (s.camera.width / 2.0) / s.camera.fx;
  const double half_h = s.trajectory.altitude_m * (s.camera.height / 2.0) / s.camera.fy;
  const double reach = std::hypot(half_w, half_h) + s.trajectory.margin_m;  // any heading
  const double w = box.width / ppm * (1.0 - 2.0 * shrink) - 2.0 * reach;
  const double h = box.height / ppm * (1.0 - 2.0 * shrink) - 2.0 * reach;
  if (w <= 0.0 || h <= 0.0) throw Error("scenario: the lawnmower's footprint does not fit in the imagery");
  const cv::Point2d sw = map.pixel_to_local(cv::Point2d(box.x, box.y + box.height - 1));
  *origin_local = sw + cv::Point2d(box.width / ppm * shrink + reach, box.height / ppm * shrink + reach);
  return make_lawnmower(w, h, s.trajectory);
}

}  // namespace

nlohmann::json SimulationSummary::to_json() const {
  return {{"frames", frames},
          {"duration_s", duration_s},
          {"path_length_m", path_length_m},
          {"footprint_m", {footprint_width_m, footprint_height_m}},
          {"mean_altitude_m", mean_altitude_m},
          {"placement", placement}};
}

SimulationSummary simulate(const Scenario& s, const std::string& out_dir, const Progress& progress) {
  const Map map = build_map(s.map);
  const double world_ppm = s.world.px_per_m > 0.0 ? s.world.px_per_m : finest_input_px_per_m(s.world, map.grid());
  MapOptions world_options = s.world;
  world_options.colour = true;  // frames in colour where the world has it
  const Map world = build_map_on_grid(world_options, rescaled_grid(map.grid(), world_ppm));
  const cv::Mat valid = common_valid(map, world);

  std::unique_ptr<Trajectory> path;
  Placement placement;
  if (s.trajectory.kind == "log") {
    path = std::make_unique<Trajectory>(load_imav_log(s.trajectory));
    placement = fit_placement(*path, s.camera, s.camera.rate_hz, map, valid);
  } else {
    for (double shrink = 0.0;; shrink += kLawnmowerShrink) {
      cv::Point2d origin;
      path = std::make_unique<Trajectory>(lawnmower_for(map, valid, s, shrink, &origin));
      try {
        placement = fit_placement(*path, s.camera, s.camera.rate_hz, map, valid, false);
        break;
      } catch (const Error&) {
        if (shrink > 0.3) throw;
      }
    }
  }

  std::vector<double> times;
  for (long k = 0;; ++k) {
    const double t = placement.start_s + static_cast<double>(k) / s.camera.rate_hz;
    if (t > placement.end_s + 1e-9 || (s.max_frames > 0 && static_cast<int>(k) >= s.max_frames)) break;
    times.push_back(t);
  }
  const double end_s = times.back();

  std::mt19937_64 rng(s.seed);
  const PhotometricModel photometric(s.noise, placement.start_s, end_s, rng);
  auto attitude = [&](double t) { return placement.place(path->attitude_at(t)); };
  auto altitude = [&](double t) { return -path->at(t).down; };

  Dataset d;
  d.folder = out_dir;
  prepare_dataset_folder(out_dir);
  d.imu = simulate_imu(attitude, placement.start_s, end_s, s.imu_rate_hz, kImuPhaseS, s.noise, rng);
  d.altitude = simulate_altitude(altitude, placement.start_s, end_s, s.altitude_rate_hz, kAltitudePhaseS, s.noise, rng);

  FrameRenderer renderer(world);
  SimulationSummary summary;
  cv::Point2d previous;
  for (size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    const CameraPose pose = placement.camera_pose(*path, t);
    const cv::Mat frame = photometric.apply(renderer.render(s.camera, pose), t, rng);
    const std::int64_t t_ns = to_ns(t);
    const std::string name = std::to_string(t_ns) + ".png";
    if (!cv::imwrite(out_dir + "/cam0/data/" + name, frame)) throw Error("dataset: cannot write frame " + name);
    d.frames.push_back({t_ns, name});

    GroundTruthRecord g;
    g.t_ns = t_ns;
    const cv::Point2d px = map.local_to_pixel(pose.east_north);
    const LatLon ll = map.pixel_to_latlon(px);
    g.lat = ll.lat, g.lon = ll.lon, g.alt_m = pose.altitude;
    roll_pitch_yaw(pose.attitude, &g.roll, &g.pitch, &g.yaw);
    g.map_x_px = px.x, g.map_y_px = px.y;
    d.groundtruth.push_back(g);

    if (k > 0) summary.path_length_m += cv::norm(pose.east_north - previous);
    previous = pose.east_north;
    summary.mean_altitude_m += pose.altitude / static_cast<double>(times.size());
    if (progress) progress(static_cast<int>(k) + 1, static_cast<int>(times.size()));
  }

  summary.frames = static_cast<int>(times.size());
  summary.duration_s = end_s - placement.start_s;
  summary.footprint_width_m = summary.mean_altitude_m * s.camera.width / s.camera.fx;
  summary.footprint_height_m = summary.mean_altitude_m * s.camera.height / s.camera.fy;
  summary.placement = placement.to_json();

  const MapGrid& g = map.grid();
  d.meta = {{"format", "hopnav-dataset/1"},
            {"name", s.name},
            {"seed", s.seed},
            {"camera",
             {{"model", "pinhole"}, {"width", s.camera.width}, {"height", s.camera.height}, {"fx", s.camera.fx},
              {"fy", s.camera.fy}, {"cx", s.camera.cx}, {"cy", s.camera.cy}, {"rate_hz", s.camera.rate_hz},
              {"encoding", world.colour().empty() ? "mono8" : "bgr8"},
              {"mounting", "looking down; image top towards the nose (camera x = body right, y = body back, z = body down)"}}},
            {"rates", {{"imu_hz", s.imu_rate_hz}, {"altitude_hz", s.altitude_rate_hz}}},
            {"map",
             {{"rasters", s.map.rasters},
              {"px_per_m", g.px_per_m},
              {"grid",
               {{"proj", g.proj_definition()}, {"centre_lat", g.centre.lat}, {"centre_lon", g.centre.lon},
                {"px_per_m", g.px_per_m}, {"width", g.width}, {"height", g.height},
                {"origin_east_m", g.origin_east}, {"origin_north_m", g.origin_north}}}}},
            {"world", {{"rasters", s.world.rasters}, {"px_per_m", world_ppm}}},
            {"conventions",
             {{"time", "integer nanoseconds"},
              {"attitude", "quaternion (w, x, y, z) rotating body forward-right-down vectors into local NED; "
                           "roll, pitch, yaw Z-Y-X, yaw clockwise from north, radians"},
              {"groundtruth", "the camera's position: lat/lon and map pixel of the point straight below it"},
              {"altitude", "metres above the flat ground the frames are rendered on"}}},
            {"placement", placement.to_json()},
            {"summary", summary.to_json()},
            {"scenario", s.to_json()}};
  write_dataset_tables(d);
  return summary;
}

}  // namespace hopnav
