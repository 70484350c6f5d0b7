#pragma once
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/geo/map.hpp"
#include "hopnav/localizer/localizer.hpp"
#include "hopnav/sim/dataset.hpp"

namespace hopnav {

struct FrameOutcome {
  Estimate estimate;
  cv::Point2d truth_px;
  double error_m = 0.0;  // horizontal, when the estimate has a position
};

// How well estimates' covariances describe their errors: over estimates with
// a position after the first fix, the share whose error lies inside the 1-sigma
// ellipse (squared Mahalanobis distance <= 1; 39.3 % for a true 2-D Gaussian)
// and inside the 95 % ellipse (<= 5.99), and the mean squared Mahalanobis
// distance (NEES; 2 for a true 2-D Gaussian).
struct CovarianceConsistency {
  int estimates = 0;
  double within_1sigma = 0, within_95 = 0, nees_mean = 0;
  // The NEES's mean is the outliers'; its median says what most frames are.
  double nees_median = 0;
  nlohmann::json to_json() const;
};

// Accumulates CovarianceConsistency from errors and their covariances.
class ConsistencyCounter {
 public:
  void add(cv::Point2d error_m, const cv::Matx22d& covariance_m2);
  CovarianceConsistency result() const;

 private:
  std::vector<double> nees_;
};

struct MethodReport {
  std::string name;
  std::vector<FrameOutcome> frames;
  std::map<std::string, int> rejected;
  // The first fix: its frame (-1: none came) and how long after the flight's
  // first frame it came. Until then nothing is scored, so a method that never
  // fixes scores nothing: its errors are NaN and every frame a failure.
  int first_fix_frame = -1;
  double first_fix_s = std::numeric_limits<double>::quiet_NaN();
  // Over the frames after the first fix (evaluation.md):
  int scored = 0;
  double rmse_m = 0, mean_m = 0, p95_m = 0, max_m = 0, failure_rate = 0;
  // Frames the matcher fixed, and of them the wrong ones: error beyond both
  // kWrongFixPx map px and kWrongFixSigmas of the fix's own 1-sigma.
  int registered = 0, wrong_fixes = 0;
  double wrong_fix_rate = 0;
  // Dead reckoning's yardstick: the true path flown over the scored frames,
  // the RMSE as a share of it (the paper's flow alone: 169 m over 1.65 km,
  // ~10 %), and the last scored frame's error.
  double path_length_m = 0, drift_percent = 0, end_error_m = 0;
  // Frames over steep ground (terrain relief under the footprint above
  // kSteepReliefShare of the height; datasets rendered over terrain only).
  static constexpr double kSteepReliefShare = 0.1;
  int steep_frames = 0;
  double rmse_steep_m = 0;
  static constexpr double kWrongFixPx = 3.0;
  static constexpr double kWrongFixSigmas = 3.0;
  // Every estimate, the registered ones, the predicted (and lost) ones.
  CovarianceConsistency covariance, covariance_registered, covariance_predicted;
  std::map<int, int> windows;  // frames matched per window side, map px (0: none matched)
  double ms_median = 0, ms_p99 = 0, hz = 0;
  double cpu_ms_median = 0;  // the frame's CPU time (ms_* are wall time)
  // Median per stage over the accepted frames, ms.
  double rectify_ms = 0, flow_ms = 0, search_ms = 0, global_ms_mean = 0;
  nlohmann::json to_json() const;
};

// The map options of the scenario a dataset was rendered from.
MapOptions dataset_map_options(const Dataset& d);
// The map of a dataset, on exactly the grid its ground truth uses.
Map dataset_map(const Dataset& d);
CameraOptions dataset_camera(const Dataset& d);
// `config` with the dataset's camera.
HopConfig with_dataset_camera(HopConfig config, const Dataset& d);
// `config` with the dataset's camera and the localiser options of `method`.
HopConfig method_config(const std::string& method, const Dataset& d, const HopConfig& config);

// The localiser options of each method of the report: "hop" (as configured),
// "hop_no_of" (no optical flow: search around the last position), "of_only"
// (dead reckoning from the first fix), "ncc" (matchTemplate in the coarse square).
LocalizerOptions method_options(const std::string& method, const LocalizerOptions& configured);
// The methods method_options knows.
const std::vector<std::string>& method_names();

using EvalProgress = std::function<void(const std::string& method, int done, int total)>;

// Runs one method over the dataset on one thread: sensors are fed in time
// order, each frame once every reading up to max_sensor_gap_s after it is in.
MethodReport run_method(const std::string& method, const Dataset& d, const Map& map, const HopConfig& config,
                        const EvalProgress& progress);

}  // namespace hopnav
