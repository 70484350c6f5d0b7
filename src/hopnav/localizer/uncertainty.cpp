#include "hopnav/localizer/uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hopnav/config/json_reader.hpp"

namespace hopnav {

void UncertaintyOptions::read(JsonReader& in) {
  fix_model = in.choice("fix_model", fix_model, {"adaptive", "fixed"}, "a fix's covariance: adaptive (its scatter measured from the innovations, its match's shape, the map's georeference error) or fixed (fix_sigma_px and the georeference error)");
  match_scale = in.number("match_scale", match_scale, 0.0, 1e9, "the match's noise-only covariance (correlation peak curvature) is multiplied by this");
  min_fix_sigma_px = in.number("min_fix_sigma_px", min_fix_sigma_px, 0.0, 1000.0, "a fix's measured scatter is at least this, map px");
  weak_score_margin = in.number("weak_score_margin", weak_score_margin, 0.0, 100.0, "a fix whose score is within this share above the matcher's threshold is a weak one");
  weak_fix_sigma_px = in.number("weak_fix_sigma_px", weak_fix_sigma_px, 0.0, 1000.0, "a weak fix's extra 1-sigma at the threshold, map px, falling to 0 at the margin");
  attitude_sigma_deg = in.number("attitude_sigma_deg", attitude_sigma_deg, 0.0, 90.0, "roll and pitch error of the frames' attitude, 1-sigma, degrees: moves a fix by the height times the angle");
  innovation_window = in.integer("innovation_window", innovation_window, 1, 100000, "innovations (fix against the previous fix moved by the flow) the scatter is measured over");
  innovation_min = in.integer("innovation_min", innovation_min, 1, 100000, "innovations needed before the measured scatter replaces fix_sigma_px");
}

nlohmann::json UncertaintyOptions::to_json() const {
  return {{"fix_model", fix_model},           {"match_scale", match_scale},
          {"min_fix_sigma_px", min_fix_sigma_px}, {"weak_score_margin", weak_score_margin},
          {"weak_fix_sigma_px", weak_fix_sigma_px}, {"attitude_sigma_deg", attitude_sigma_deg},
          {"innovation_window", innovation_window},
          {"innovation_min", innovation_min}};
}

void FixScatter::add(cv::Point2d innovation_m) {
  samples_.push_back(innovation_m.dot(innovation_m) / 4.0);
  while (static_cast<int>(samples_.size()) > options_.innovation_window) samples_.pop_front();
}

std::optional<double> FixScatter::sigma_m() const {
  if (static_cast<int>(samples_.size()) < options_.innovation_min) return std::nullopt;
  double sum = 0.0;
  for (double s : samples_) sum += s;
  return std::sqrt(std::max(0.0, sum / static_cast<double>(samples_.size())));
}

cv::Matx22d isotropic_covariance(double sigma_m) { return cv::Matx22d(sigma_m * sigma_m, 0.0, 0.0, sigma_m * sigma_m); }

double horizontal_sigma_m(const cv::Matx22d& c) {
  const double mean = (c(0, 0) + c(1, 1)) / 2.0;
  const double half_gap = std::hypot((c(0, 0) - c(1, 1)) / 2.0, c(0, 1));
  return std::sqrt(std::max(0.0, mean + half_gap));
}

double squared_mahalanobis(cv::Point2d error, const cv::Matx22d& c) {
  const double det = c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0);
  if (!(det > 0.0)) {
    return error.x == 0.0 && error.y == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  }
  return (c(1, 1) * error.x * error.x - 2.0 * c(0, 1) * error.x * error.y + c(0, 0) * error.y * error.y) / det;
}

bool within_sigmas(cv::Point2d offset_m, const cv::Matx22d& covariance, double sigmas) {
  return squared_mahalanobis(offset_m, covariance) <= sigmas * sigmas;
}

cv::Matx22d east_north(const cv::Matx22d& c) { return cv::Matx22d(c(0, 0), -c(0, 1), -c(1, 0), c(1, 1)); }

cv::Matx22d fix_covariance_m2(const FixErrorSources& s, double px_per_m, const UncertaintyOptions& o,
                              double fix_sigma_px) {
  const cv::Matx22d georeference = isotropic_covariance(s.georeference_sigma_m);
  if (o.fix_model == "fixed") return isotropic_covariance(fix_sigma_px / px_per_m) + georeference;
  const double scatter =
      s.scatter_sigma_m ? std::max(*s.scatter_sigma_m, o.min_fix_sigma_px / px_per_m) : fix_sigma_px / px_per_m;
  const double attitude = s.altitude_m * std::tan(o.attitude_sigma_deg * CV_PI / 180.0);
  double weak = 0.0;
  if (std::isfinite(s.score_margin) && o.weak_score_margin > 0.0) {
    weak = o.weak_fix_sigma_px / px_per_m * std::clamp(1.0 - s.score_margin / o.weak_score_margin, 0.0, 1.0);
  }
  return isotropic_covariance(scatter) + isotropic_covariance(attitude) + isotropic_covariance(weak) +
         (o.match_scale / (px_per_m * px_per_m)) * s.match_px2 + georeference;
}

}  // namespace hopnav
