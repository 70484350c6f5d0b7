#include "hopnav/localizer/flow_scale.hpp"

#include <cmath>

namespace hopnav {

std::optional<FlowScale::Measurement> FlowScale::on_fix(cv::Point2d fix_m, cv::Point2d odometry_m) {
  if (baseline_m_ <= 0.0 || !std::isfinite(fix_m.x) || !std::isfinite(fix_m.y)) return std::nullopt;
  if (!anchor_) {
    anchor_ = Anchor{fix_m, odometry_m};
    return std::nullopt;
  }
  const cv::Point2d flown = odometry_m - anchor_->odometry_m;
  const double flown_m = std::sqrt(flown.dot(flown));
  if (flown_m < baseline_m_) return std::nullopt;
  const Measurement m{(fix_m - anchor_->fix_m).dot(flown) / (flown_m * flown_m), flown_m};
  anchor_ = Anchor{fix_m, odometry_m};
  return m;
}

}  // namespace hopnav
