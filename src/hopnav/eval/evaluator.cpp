#include "hopnav/eval/evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/geo/terrain_io.hpp"
#include "hopnav/core/statistics.hpp"
#include "hopnav/pipeline/localizer_pipeline.hpp"
#include "hopnav/sim/dataset_timeline.hpp"

namespace hopnav {
MapOptions dataset_map_options(const Dataset& d) {
  MapOptions options;
  JsonReader reader(d.meta.at("scenario").at("map"), "scenario.map");
  options.read(reader);
  return options;
}

Map dataset_map(const Dataset& d) {
  const MapOptions options = dataset_map_options(d);
  const nlohmann::json& g = d.meta.at("map").at("grid");
  MapGrid grid;
  grid.centre = {g.at("centre_lat").get<double>(), g.at("centre_lon").get<double>()};
  grid.px_per_m = g.at("px_per_m");
  grid.width = g.at("width");
  grid.height = g.at("height");
  grid.origin_east = g.at("origin_east_m");
  grid.origin_north = g.at("origin_north_m");
  return build_map_on_grid(options, grid);
}

CameraOptions dataset_camera(const Dataset& d) {
  // The camera's own keys, validated as a configuration's; the dataset's
  // meta.json adds descriptive ones (model, mounting, encoding).
  JsonReader in(d.meta.at("camera"), "meta.json camera");
  CameraOptions camera;
  camera.read(in);
  return camera;
}

HopConfig with_dataset_camera(HopConfig config, const Dataset& d) {
  config.camera = dataset_camera(d);
  return config;
}

namespace {
// The DEM a dataset was rendered over and the height its barometer reads 0
// at (meta.json "terrain"), or none for flat ground.
struct DatasetDem {
  std::string path;
  double altitude_zero_m = 0.0;
};
std::optional<DatasetDem> dataset_dem(const Dataset& d) {
  const nlohmann::json& t = d.meta.value("terrain", nlohmann::json());
  if (!t.is_object()) return std::nullopt;
  return DatasetDem{d.folder + "/" + t.at("dem").get<std::string>(), t.at("altitude_zero_m").get<double>()};
}
}  // namespace

const std::vector<std::string>& method_names() {
  static const std::vector<std::string> names = {"hop", "hop_dem", "hop_no_of", "of_only", "hog", "cfog", "ncc", "gncc", "orb", "sift"};
  return names;
}

LocalizerOptions method_options(const std::string& method, const LocalizerOptions& configured) {
  LocalizerOptions o = configured;
  if (method == "hop" || method == "hop_dem") return o;
  if (method == "hop_no_of") {
    o.motion = "none";
    return o;
  }
  if (method == "of_only") {
    o.register_frames = false;
    return o;
  }
  if (method == "ncc") {
    o.matcher = "ncc";
    return o;
  }
  if (method == "hog") {
    o.matcher = "hop";
    return o;
  }
  if (method == "cfog") {
    o.matcher = "cfog";
    return o;
  }
  if (method == "gncc") {
    o.matcher = "gradient_ncc";
    return o;
  }
  if (method == "orb" || method == "sift") {
    o.matcher = method;
    return o;
  }
  throw Error("eval: unknown method '" + method + "' (hop, hop_dem, hop_no_of, of_only, hog, cfog, ncc, gncc, orb, sift)");
}

HopConfig method_config(const std::string& method, const Dataset& d, const HopConfig& config) {
  HopConfig c = with_dataset_camera(config, d);
  // The dataset's map is the scenario's, and so is its georeference error.
  c.map.georeference_sigma_m = dataset_map_options(d).georeference_sigma_m;
  c.localizer = method_options(method, config.localizer);
  if (method == "hop_dem") {
    // HOP given the terrain the flight was rendered over, as map.dem.
    const std::optional<DatasetDem> dem = dataset_dem(d);
    if (!dem) throw Error("eval: method 'hop_dem' needs a dataset rendered over terrain (scenario 'terrain')");
    c.map.dem = dem->path;
    c.map.dem_altitude_zero_m = dem->altitude_zero_m;
  }
  return c;
}

void ConsistencyCounter::add(cv::Point2d error_m, const cv::Matx22d& covariance_m2) {
  nees_.push_back(squared_mahalanobis(error_m, covariance_m2));
}

CovarianceConsistency ConsistencyCounter::result() const {
  // The 95 % point of the chi-square distribution with 2 degrees of freedom.
  constexpr double kChi2_95 = 5.991;
  CovarianceConsistency c;
  c.estimates = static_cast<int>(nees_.size());
  if (nees_.empty()) return c;
  double sum = 0.0;
  for (double d : nees_) {
    c.within_1sigma += d <= 1.0;
    c.within_95 += d <= kChi2_95;
    sum += d;
  }
  const auto n = static_cast<double>(nees_.size());
  c.within_1sigma /= n;
  c.within_95 /= n;
  c.nees_mean = sum / n;
  c.nees_median = percentile(nees_, 50);
  return c;
}

nlohmann::json CovarianceConsistency::to_json() const {
  return {{"estimates", estimates}, {"within_1sigma", within_1sigma}, {"within_95", within_95},
          {"nees_mean", nees_mean}, {"nees_median", nees_median}};
}

std::vector<double> frame_relief_m(const Dataset& d, const Map& map) {
  std::vector<double> relief(d.groundtruth.size(), 0.0);
  const std::optional<DatasetDem> dem = dataset_dem(d);
  if (!dem) return relief;
  const double terrain_ppm = d.meta.at("scenario").at("terrain").at("px_per_m").get<double>();
  const Terrain terrain = load_terrain(dem->path, terrain_grid(map.grid(), terrain_ppm));
  const double half_per_m = footprint_half_per_m(dataset_camera(d));
  for (size_t k = 0; k < d.groundtruth.size(); ++k) {
    const GroundTruthRecord& g = d.groundtruth[k];
    const cv::Point2d en = map.pixel_to_local({g.map_x_px, g.map_y_px});
    relief[k] = terrain.relief_around(en, g.alt_m * half_per_m);
  }
  return relief;
}

MethodReport run_method(const std::string& method, const Dataset& d, const Map& map, const HopConfig& config,
                        const EvalProgress& progress) {
  const HopConfig configured = method_config(method, d, config);
  const LocalizerOptions& options = configured.localizer;
  Localizer localizer(map, configured, load_map_terrain(configured.map, map.grid()));
  MethodReport report;
  report.name = method;
  std::vector<double> errors, times, cpu_times, rectify, flow, search;
  const std::vector<double> relief = frame_relief_m(d, map);
  double steep_sum2 = 0.0;
  cv::Point2d last_truth;
  bool have_truth = false;
  double global_total = 0.0;
  int failures = 0;
  bool fixed_once = false;
  ConsistencyCounter all, registered_only, predicted_only;
  size_t k = 0;  // frames localised so far, in time order
  // The node's path: the same pipeline, in its deterministic mode.
  LocalizerPipeline pipeline(localizer, PipelineOptions{}, [&](const PipelineOutput& o) {
    FrameOutcome out;
    out.estimate = o.estimate;
    out.truth_px = {d.groundtruth[k].map_x_px, d.groundtruth[k].map_y_px};
    if (out.estimate.accepted) {
      ++report.windows[out.estimate.window_px];
      const StageTimes& st = out.estimate.times;
      times.push_back(st.total_ms);
      cpu_times.push_back(st.cpu_ms);
      rectify.push_back(st.rectify_ms);
      flow.push_back(st.flow_ms);
      search.push_back(st.search_ms);
      global_total += st.global_ms;
    }
    if (out.estimate.has_position) {
      out.error_m = cv::norm(out.estimate.map_px - out.truth_px) / map.px_per_m();
      if (fixed_once) {
        errors.push_back(out.error_m);
        report.end_error_m = out.error_m;
        if (have_truth) report.path_length_m += cv::norm(out.truth_px - last_truth) / map.px_per_m();
        last_truth = out.truth_px, have_truth = true;
        if (relief[k] > MethodReport::kSteepReliefShare * d.groundtruth[k].alt_m) {
          ++report.steep_frames;
          steep_sum2 += out.error_m * out.error_m;
        }
        // A rejected frame (bad input, no sensor sample at its time) is no fix,
        // whatever state the track it reports was in: the node publishes none
        // for it. Before, the last frame of every flight (its attitude after
        // the log's end) counted as a registered fix at the track's stale place.
        const bool registered = out.estimate.accepted && out.estimate.state == TrackState::registered;
        failures += !registered;
        // The error on (east, north) axes, as the covariance.
        const cv::Point2d d = out.estimate.map_px - out.truth_px;
        const cv::Point2d error_en(d.x / map.px_per_m(), -d.y / map.px_per_m());
        all.add(error_en, out.estimate.covariance_en_m2);
        (registered ? registered_only : predicted_only).add(error_en, out.estimate.covariance_en_m2);
        if (registered && options.register_frames) {
          ++report.registered;
          const double limit_m = std::max(MethodReport::kWrongFixPx / map.px_per_m(),
                                          MethodReport::kWrongFixSigmas * out.estimate.sigma_m());
          report.wrong_fixes += out.error_m > limit_m;
        }
      }
      if (!fixed_once) {
        report.first_fix_frame = static_cast<int>(k);
        report.first_fix_s = static_cast<double>(out.estimate.t_ns - d.frames.front().t_ns) * 1e-9;
      }
      fixed_once = true;
    }
    report.frames.push_back(out);
    ++k;
    if (progress) progress(method, static_cast<int>(k), static_cast<int>(d.frames.size()));
  });
  replay_dataset(d, [&](PipelineInput input) {
    pipeline.push(std::move(input));
    pipeline.drain();
  });
  pipeline.flush();
  report.rejected = localizer.rejected();
  report.scored = static_cast<int>(errors.size());
  report.covariance = all.result();
  report.covariance_registered = registered_only.result();
  report.covariance_predicted = predicted_only.result();
  if (report.registered > 0) report.wrong_fix_rate = report.wrong_fixes / static_cast<double>(report.registered);
  if (errors.empty()) {
    // No fix, or none after the first: nothing to score, and no frame had a fix.
    const double none = std::numeric_limits<double>::quiet_NaN();
    report.mean_m = report.rmse_m = report.p95_m = report.max_m = report.end_error_m = none;
    report.failure_rate = 1.0;
  } else {
    double sum = 0, sum2 = 0;
    for (double e : errors) sum += e, sum2 += e * e;
    report.mean_m = sum / static_cast<double>(errors.size());
    report.rmse_m = std::sqrt(sum2 / static_cast<double>(errors.size()));
    report.p95_m = percentile(errors, 95);
    report.max_m = *std::max_element(errors.begin(), errors.end());
    report.failure_rate = options.register_frames ? failures / static_cast<double>(errors.size()) : 1.0;
    if (report.path_length_m > 0.0) report.drift_percent = 100.0 * report.rmse_m / report.path_length_m;
    if (report.steep_frames > 0) report.rmse_steep_m = std::sqrt(steep_sum2 / report.steep_frames);
  }
  if (!times.empty()) {
    report.ms_median = percentile(times, 50);
    report.ms_p99 = percentile(times, 99);
    report.cpu_ms_median = percentile(cpu_times, 50);
    double total = 0;
    for (double t : times) total += t;
    report.hz = 1000.0 * static_cast<double>(times.size()) / total;
    report.rectify_ms = percentile(rectify, 50);
    report.flow_ms = percentile(flow, 50);
    report.search_ms = percentile(search, 50);
    report.global_ms_mean = global_total / static_cast<double>(times.size());
  }
  return report;
}

nlohmann::json MethodReport::to_json() const {
  nlohmann::json windows_json = nlohmann::json::object();
  for (const auto& [side, n] : windows) windows_json[std::to_string(side)] = n;
  return {{"rmse_m", rmse_m},        {"mean_m", mean_m},           {"p95_m", p95_m},
          {"max_m", max_m},          {"failure_rate", failure_rate}, {"ms_per_frame_median", ms_median},
          {"ms_per_frame_p99", ms_p99}, {"cpu_ms_per_frame_median", cpu_ms_median}, {"hz", hz},
          {"frames_scored", scored},
          {"first_fix_frame", first_fix_frame},
          {"first_fix_s", first_fix_s},
          {"stage_ms", {{"rectify_median", rectify_ms}, {"flow_median", flow_ms}, {"search_median", search_ms},
                        {"global_mean_per_frame", global_ms_mean}}},
          {"rejected", rejected},
          {"registered", registered},
          {"wrong_fixes", wrong_fixes},
          {"wrong_fix_rate", wrong_fix_rate},
          {"path_length_m", path_length_m},
          {"drift_percent", drift_percent},
          {"end_error_m", end_error_m},
          {"steep_frames", steep_frames},
          {"rmse_steep_m", rmse_steep_m},
          {"covariance", covariance.to_json()},
          {"covariance_registered", covariance_registered.to_json()},
          {"covariance_predicted", covariance_predicted.to_json()},
          {"frames_per_window_px", windows_json}};
}

}  // namespace hopnav
