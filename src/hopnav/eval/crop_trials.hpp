#pragma once
#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "hopnav/geo/map.hpp"
#include "hopnav/localizer/matcher.hpp"
#include "hopnav/search/registrar.hpp"

namespace hopnav {

// Registration of frames cut from a "world" raster on the map's own grid, so
// the true place of every frame is known exactly: the instrument behind the
// demo, the accuracy tests and the accuracy benchmark.
struct CropTrialOptions {
  int count = 100;
  unsigned seed = 1;
  double max_shift_px = 15.0;  // prediction error, uniform per axis
  int frame_margin = 8;        // pixels around the window, as a real crop has
  // Frames whose window has less texture (mean gradient magnitude, grey
  // levels per px) are not drawn: nothing can be registered on a blank field.
  double min_texture = 0.0;
  // Place the prediction this far from the truth instead (0: off). Used to
  // collect scores of searches that cannot contain the right answer.
  double wrong_offset_px = 0.0;
};

struct CropTrial {
  cv::Point2d truth;      // window centre, map px
  cv::Point2d predicted;  // window centre given to the local search
  Registration result;
  double error_px = 0.0;
  double texture = 0.0;
  double ms = 0.0;
};

// Mean gradient magnitude of an 8-bit image (Sobel, grey levels per pixel).
double texture_of(const cv::Mat& grey);

// Draws frames where map and world both have data. `global`: whole-map search
// instead of a local search around the (shifted) truth.
std::vector<CropTrial> run_crop_trials(const Map& map, const Map& world, Registrar& registrar,
                                       const CropTrialOptions& options, bool global);

// The same crops, registered by `locate` (frame, predicted window centre);
// the registrar gives the window and the map area it may use.
using LocateNear = std::function<Registration(const cv::Mat& frame, cv::Point2d predicted)>;
std::vector<CropTrial> run_crop_trials(const Map& map, const Map& world, Registrar& registrar,
                                       const CropTrialOptions& options, const LocateNear& locate);
// A localiser matcher as a LocateNear: the crop is a fully covered frame.
LocateNear locate_by(Matcher& matcher);

// Probability that a random positive scores below a random negative (ties
// count half): the ROC area of "lower score = right match".
double auc_lower_is_positive(const std::vector<double>& positives,
                             const std::vector<double>& negatives);

double fraction_within(const std::vector<CropTrial>& trials, double px, bool require_fixed);
double median_error_px(const std::vector<CropTrial>& trials);

}  // namespace hopnav
