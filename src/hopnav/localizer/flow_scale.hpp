#pragma once
#include <optional>
#include <opencv2/core.hpp>

namespace hopnav {

// The flow's scale measured against the fixes. Without map.dem the flow's
// steps take the height above the ground from the barometer's height above
// the take-off ground (and the heights the searches find), off by the
// relief's share wherever the ground lies above or below it; a track that
// keeps registering is not. Between two of its fixes the flow moved the
// track by its odometry and the fixes by their difference: the ratio along
// the motion is the true height over the height the frames were taken at.
// A fix's own error over the baseline is the ratio's, so it is measured only
// once the flow has moved `baseline_m` since the anchor (a fix), which then
// moves to the fix that measured it.
class FlowScale {
 public:
  struct Measurement {
    double scale = 1.0;     // the fixes' displacement along the flow's, over the flow's
    double flown_m = 0.0;   // the flow's displacement it was measured over
  };
  explicit FlowScale(double baseline_m) : baseline_m_(baseline_m) {}
  // The track registered at `fix_m` when the flow's odometry (the sum of its
  // steps, never reset) was at `odometry_m`, both in metres on the map's
  // axes; a measurement once the baseline is reached, nothing before or
  // while off (baseline 0).
  std::optional<Measurement> on_fix(cv::Point2d fix_m, cv::Point2d odometry_m);
  // The track broke (a lost stretch, a jump, a frame gap): the next fix is
  // the new anchor.
  void reset() { anchor_.reset(); }

 private:
  struct Anchor {
    cv::Point2d fix_m, odometry_m;
  };
  double baseline_m_;
  std::optional<Anchor> anchor_;
};

}  // namespace hopnav
