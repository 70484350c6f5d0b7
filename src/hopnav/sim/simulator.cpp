#include "hopnav/sim/simulator.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/geo/terrain_io.hpp"
#include "hopnav/sim/dataset.hpp"
#include "hopnav/sim/frame_renderer.hpp"
#include "hopnav/sim/frame_timing.hpp"
#include "hopnav/sim/motion_blur.hpp"
#include "hopnav/sim/sensors.hpp"
#include "hopnav/sim/canopy.hpp"
#include "hopnav/sim/synthetic_terrain.hpp"
#include "hopnav/sim/photometric.hpp"
#include "hopnav/sim/placement.hpp"

namespace hopnav {
namespace {
// Sensor clocks are offset from the camera's so no timestamps coincide.
constexpr double kImuPhaseS = 0.0031;
constexpr double kAltitudePhaseS = 0.0073;
// Lawnmower: shrink the area by this fraction per side until the path fits.
constexpr double kLawnmowerShrink = 0.03;
// Random streams of the error sources added after the first ones, seeded
// apart so that switching one on leaves the others' draws unchanged.
constexpr unsigned kTerrainStream = 1, kTimingStream = 2;

std::mt19937_64 stream(unsigned seed, unsigned which) {
  std::seed_seq s{seed, which};
  return std::mt19937_64(s);
}

// The ground under the flight, on the map's area (heights from its lowest
// point), or none.
std::unique_ptr<Terrain> make_terrain(const Scenario& s, const Map& map, double* lowest_abs) {
  *lowest_abs = 0.0;
  if (!s.terrain.ground_enabled()) return nullptr;
  const MapGrid grid = terrain_grid(map.grid(), s.terrain.px_per_m);
  Terrain t;
  if (!s.terrain.dem.empty()) {
    t = load_terrain(s.terrain.dem, grid);
  } else {
    std::mt19937_64 rng = stream(s.seed, kTerrainStream);
    t = synthetic_terrain(grid, s.terrain, rng);
  }
  *lowest_abs = t.lowest();
  return std::make_unique<Terrain>(t.raised(-t.lowest()));
}

// The same path `lift_m` higher: a vehicle flying the log's altitudes above
// the highest ground of the area.
std::vector<PoseSample> lifted(std::vector<PoseSample> samples, double lift_m) {
  for (auto& p : samples) p.down -= lift_m;
  return samples;
}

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

  double terrain_lowest_abs = 0.0;
  const std::unique_ptr<Terrain> terrain = make_terrain(s, map, &terrain_lowest_abs);
  // The vehicle flies the path's heights above the highest ground: it is
  // never lower above the ground than the path says, and higher over valleys.
  // (The fit then holds the footprints of flat ground at those heights,
  // which are at least as large as over the terrain.)
  const double lift = terrain ? terrain->highest() : 0.0;
  // What the camera sees: the ground, or the ground with the tree canopy on
  // it (the truth and the DEM stay on the ground).
  cv::Mat canopy;
  std::unique_ptr<Terrain> surface;
  if (s.terrain.canopy.enabled()) {
    const MapGrid canopy_grid = terrain_grid(map.grid(), s.terrain.canopy.px_per_m);
    canopy = canopy_heights(world, canopy_grid, s.terrain.canopy);
    surface = std::make_unique<Terrain>(surface_with_canopy(terrain.get(), canopy_grid, canopy));
  }
  const Terrain* seen = surface ? surface.get() : terrain.get();

  std::unique_ptr<Trajectory> path;
  Placement placement;
  if (s.trajectory.kind == "log") {
    path = std::make_unique<Trajectory>(lifted(load_imav_log(s.trajectory), lift));
    placement = fit_placement(*path, s.camera, s.camera.rate_hz, map, valid);
  } else {
    for (double shrink = 0.0;; shrink += kLawnmowerShrink) {
      cv::Point2d origin;
      path = std::make_unique<Trajectory>(lifted(lawnmower_for(map, valid, s, shrink, &origin), lift));
      try {
        placement = fit_placement(*path, s.camera, s.camera.rate_hz, map, valid, false);
        break;
      } catch (const Error&) {
        if (shrink > 0.3) throw;
      }
    }
  }

  std::mt19937_64 timing_rng = stream(s.seed, kTimingStream);
  const std::vector<FrameTime> times = frame_times(placement.start_s, placement.end_s, s.camera.rate_hz,
                                                   s.max_frames, s.noise, timing_rng);
  const double end_s = std::max(times.back().capture_s, times.back().stamp_s);

  std::mt19937_64 rng(s.seed);
  const PhotometricModel photometric(s.noise, placement.start_s, end_s, rng);
  auto attitude = [&](double t) { return placement.place(path->attitude_at(t)); };
  // The barometer is zeroed on the ground the flight starts over.
  const double baro_zero = terrain ? terrain->height_at(placement.camera_pose(*path, placement.start_s).east_north) : 0.0;
  auto altitude = [&](double t) { return -path->at(t).down - baro_zero; };

  Dataset d;
  d.folder = out_dir;
  prepare_dataset_folder(out_dir);
  d.imu = simulate_imu(attitude, placement.start_s, end_s, s.imu_rate_hz, kImuPhaseS, s.noise, rng);
  d.altitude = simulate_altitude(altitude, placement.start_s, end_s, s.altitude_rate_hz, kAltitudePhaseS, s.noise, rng);

  FrameRenderer renderer(world);
  RenderEffects effects;
  effects.distortion = s.camera.distortion;
  effects.line_delay_s = s.noise.line_delay_us * 1e-6;
  effects.terrain = seen;
  SimulationSummary summary;
  cv::Point2d previous;
  for (size_t k = 0; k < times.size(); ++k) {
    const double t = times[k].capture_s;
    const CameraPose pose = placement.camera_pose(*path, t);
    const PoseAt pose_at = [&](double dt) { return placement.camera_pose(*path, t + dt); };
    cv::Mat view = effects.ideal() ? renderer.render(s.camera, pose) : renderer.render(s.camera, pose_at, effects);
    if (s.noise.exposure_ms > 0.0) {
      view = motion_blur(view, FrameRenderer::image_motion(s.camera, pose_at, s.noise.exposure_ms * 1e-3, seen));
    }
    const cv::Mat frame = photometric.apply(view, t, rng);
    const std::int64_t t_ns = to_ns(times[k].stamp_s);
    const std::string name = std::to_string(t_ns) + ".png";
    if (!cv::imwrite(out_dir + "/cam0/data/" + name, frame)) throw Error("dataset: cannot write frame " + name);
    d.frames.push_back({t_ns, name});

    GroundTruthRecord g;
    g.t_ns = t_ns;
    const cv::Point2d px = map.local_to_pixel(pose.east_north);
    const LatLon ll = map.pixel_to_latlon(px);
    const double ground = terrain ? terrain->height_at(pose.east_north) : 0.0;
    g.lat = ll.lat, g.lon = ll.lon, g.alt_m = pose.altitude - ground;
    roll_pitch_yaw(pose.attitude, &g.roll, &g.pitch, &g.yaw);
    g.map_x_px = px.x, g.map_y_px = px.y;
    d.groundtruth.push_back(g);

    if (k > 0) summary.path_length_m += cv::norm(pose.east_north - previous);
    previous = pose.east_north;
    summary.mean_altitude_m += g.alt_m / static_cast<double>(times.size());
    if (progress) progress(static_cast<int>(k) + 1, static_cast<int>(times.size()));
  }

  summary.frames = static_cast<int>(times.size());
  summary.duration_s = times.back().capture_s - placement.start_s;
  summary.footprint_width_m = summary.mean_altitude_m * s.camera.width / s.camera.fx;
  summary.footprint_height_m = summary.mean_altitude_m * s.camera.height / s.camera.fy;
  summary.placement = placement.to_json();

  nlohmann::json terrain_meta = nullptr;
  if (terrain) {
    // The heights as a DEM a localiser can take (map.dem), in absolute
    // metres, and the height at which the barometer reads 0.
    const std::string dem = "terrain.tif";
    write_terrain_geotiff(terrain->raised(terrain_lowest_abs), out_dir + "/" + dem);
    terrain_meta = {{"dem", dem},
                    {"synthetic", s.terrain.dem.empty()},
                    {"altitude_zero_m", baro_zero + terrain_lowest_abs},
                    {"relief_m", terrain->highest() - terrain->lowest()}};
  }
  nlohmann::json canopy_meta = nullptr;
  if (!canopy.empty()) {
    canopy_meta = {{"height_m", s.terrain.canopy.height_m},
                   {"cover", canopy_cover(canopy, s.terrain.canopy.height_m)},
                   {"approximation", "darkest greenish share of the world imagery; not in terrain.tif"}};
  }
  const MapGrid& g = map.grid();
  d.meta = {{"format", "hopnav-dataset/1"},
            {"name", s.name},
            {"seed", s.seed},
            {"camera",
             {{"model", "pinhole"}, {"width", s.camera.width}, {"height", s.camera.height}, {"fx", s.camera.fx},
              {"fy", s.camera.fy}, {"cx", s.camera.cx}, {"cy", s.camera.cy}, {"rate_hz", s.camera.rate_hz},
              {"distortion", s.camera.distortion},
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
              {"groundtruth", "the camera's position at the frame's capture (its stamp may be offset): lat/lon and "
                              "map pixel of the point straight below it, alt_m its height above the ground there"},
              {"altitude", "barometric metres above the ground under the first frame (flat ground: above the ground)"}}},
            {"placement", placement.to_json()},
            {"summary", summary.to_json()},
            {"terrain", terrain_meta},
            {"canopy", canopy_meta},
            {"scenario", s.to_json()}};
  write_dataset_tables(d);
  return summary;
}

}  // namespace hopnav
