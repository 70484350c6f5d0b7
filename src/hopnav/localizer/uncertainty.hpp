#pragma once
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <deque>
#include <limits>
#include <optional>
#include <string>

namespace hopnav {
class JsonReader;

// How sure the localiser is of its position: a horizontal covariance per
// estimate, so that an estimator fusing the fixes (PX4's EKF2 gates them at a
// few sigmas) neither rejects good ones nor trusts bad ones. A fix's
// covariance has three parts:
// - its scatter, measured on the flight itself from the innovations (a fix
//   against the previous fix moved by the flow: both fixes' errors and one
//   flow step's are in it), over the last fixes; fix_sigma_px until there
//   are enough;
// - its match's own shape (the correlation peak's curvature, CFOG): a window
//   along an edge or a road is not fixed along it;
// - a weak match's doubt: a score just above the matcher's threshold is
//   where the wrong and the displaced peaks are;
// - the attitude's error, which moves the ground under the window by the
//   height times the angle: the flow step between two fixes is moved alike,
//   so no innovation sees it either;
// - the map's georeference error (map.georeference_sigma_m), which no
//   innovation sees: it moves every fix alike.
// Between fixes the covariance grows by each flow step's.
struct UncertaintyOptions {
  // "adaptive": as above; "fixed": every fix fix_sigma_px (the paper gives no
  // uncertainty; its preset keeps one fixed sigma).
  std::string fix_model = "adaptive";
  // The match's noise-only covariance counts the window's pixels as
  // independent and nothing of what changes between dates: on two-date
  // flights it was 1,000-6,000 times smaller than the errors and did not
  // predict them (docs/uncertainty.md). It is kept, scaled by this, for the
  // direction a match cannot fix.
  double match_scale = 100.0;
  // A fix's scatter is at least this, map px: the sub-pixel peak's own bias
  // and the resampling of map and frame.
  double min_fix_sigma_px = 0.5;
  // A fix whose score is within this share above the matcher's threshold
  // gets up to weak_fix_sigma_px more, in proportion to how close it is.
  // Measured on levir-2date (docs/uncertainty.md): fixes within 25 % of
  // CFOG's min_score had an RMS error of 3.5 m and 35 % beyond 4 m; those
  // above it 1.2-1.9 m and none beyond 4 m.
  double weak_score_margin = 0.25;
  double weak_fix_sigma_px = 5.0;
  // Roll and pitch error of the attitude the frames come with, 1-sigma. An
  // autopilot's estimate aided by GPS holds 0.1-0.3 degrees; without GPS, as
  // here, a MEMS AHRS's is 0.5-1 degree in manoeuvring flight
  // (docs/simulator.md). Measured on the realistic turku-single: 0.2 put 31 %
  // of the fixes beyond 3 sigma (NEES 8.2), 0.5 puts 0.1 % (NEES 1.85).
  double attitude_sigma_deg = 0.5;
  int innovation_window = 50;  // innovations the scatter is measured over
  int innovation_min = 5;      // ... and needs before it is used

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

// Covariances here are 2 x 2, m^2, on the map's axes (x east, y south)
// unless named east_north.
cv::Matx22d isotropic_covariance(double sigma_m);
// The square root of the largest eigenvalue: the 1-sigma along the least
// certain direction (what a consumer taking one number must be told).
double horizontal_sigma_m(const cv::Matx22d& covariance);
// error' C^-1 error (infinity for a singular C and a nonzero error).
double squared_mahalanobis(cv::Point2d error, const cv::Matx22d& covariance);
// An offset (m) within `sigmas` of a covariance: squared Mahalanobis <= sigmas^2.
bool within_sigmas(cv::Point2d offset_m, const cv::Matx22d& covariance, double sigmas);
// The same covariance on (east, north) axes: the cross term changes sign.
cv::Matx22d east_north(const cv::Matx22d& east_south);

// The scatter of fixes, measured from innovations: nu = fix - (previous fix
// + flow step), whose expected squared length is 2 r^2 per axis for the two
// fixes plus the step's own error, so r^2 <= E|nu|^2 / 4. The step's error is
// not taken off: the flow model's is a bound, far above what one step errs
// on most ground, and a scatter too small is the worse mistake.
class FixScatter {
 public:
  explicit FixScatter(const UncertaintyOptions& options) : options_(options) {}
  void add(cv::Point2d innovation_m);
  void clear() { samples_.clear(); }
  // Per axis, m; none until innovation_min innovations are in.
  std::optional<double> sigma_m() const;

 private:
  UncertaintyOptions options_;
  std::deque<double> samples_;  // |nu|^2 / 4 per innovation
};

// What a fix's covariance is made of besides the options.
struct FixErrorSources {
  std::optional<double> scatter_sigma_m;              // per axis, m; none: not measured yet
  cv::Matx22d match_px2 = cv::Matx22d::zeros();      // zero: the matcher gives none
  double score_margin = std::numeric_limits<double>::quiet_NaN();  // LocalMatch's; NaN: none
  double altitude_m = 0.0;                            // height above the ground
  double georeference_sigma_m = 0.0;
};

// The covariance of a fix on a map of px_per_m: the scatter at least
// min_fix_sigma_px (fix_sigma_px until measured), the match's shape scaled,
// the attitude's error at the altitude, and the map's georeference error.
// "fixed": fix_sigma_px and the georeference error only.
cv::Matx22d fix_covariance_m2(const FixErrorSources& sources, double px_per_m, const UncertaintyOptions& options,
                              double fix_sigma_px);

}  // namespace hopnav
