#include "hopnav/localizer/matcher.hpp"

#include <limits>
#include <utility>

#include "hopnav/core/error.hpp"

namespace hopnav {

std::unique_ptr<MatcherLayout> make_matcher_layout(const Map& map, const HopConfig& config, const HogOptions& hog,
                                                   std::shared_ptr<CfogMapLevels> map_levels,
                                                   std::shared_ptr<SharedGlobalSearch> global) {
  auto layout = std::make_unique<MatcherLayout>();
  layout->config = config;
  layout->config.hog = hog;
  layout->registrar = std::make_unique<Registrar>(map, layout->config, cv::Rect(), std::move(global));
  layout->matcher = make_matcher(map, layout->config, config.localizer, *layout->registrar, std::move(map_levels));
  return layout;
}

cv::Point2d vehicle_at(const LocalMatch& match, cv::Point2d offset_px) {
  if (match.refused == Reason::registration_search_off_map) {
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  }
  return match.centre - offset_px;
}

cv::Rect middle_window(const cv::Mat& rectified, int w) {
  return {(rectified.cols - w) / 2, (rectified.rows - w) / 2, w, w};
}

std::unique_ptr<Matcher> make_matcher(const Map& map, const HopConfig& config, const LocalizerOptions& options,
                                      Registrar& registrar, std::shared_ptr<CfogMapLevels> map_levels) {
  const std::string& name = options.matcher;
  if (name == "hop") return make_hop_matcher(registrar);
  if (name == "ncc" || name == "gradient_ncc") return make_ncc_matcher(map, config, options, registrar);
  if (name == "cfog") return make_cfog_matcher(map, config, options, registrar, std::move(map_levels));
  if (name == "orb" || name == "sift") return make_feature_matcher(map, config, options);
  throw Error("localizer: matcher \"" + name + "\" is not one of: hop, cfog, ncc, gradient_ncc, orb, sift");
}

}  // namespace hopnav
