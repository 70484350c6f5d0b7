#include "hopnav/localizer/matcher.hpp"

#include <utility>

#include "hopnav/core/error.hpp"

namespace hopnav {

cv::Rect middle_window(const cv::Mat& rectified, int w) {
  return {(rectified.cols - w) / 2, (rectified.rows - w) / 2, w, w};
}

std::unique_ptr<Matcher> make_matcher(const Map& map, const HopConfig& config, const LocalizerOptions& options,
                                      Registrar& registrar, std::shared_ptr<CfogMapCache> map_cubes) {
  const std::string& name = options.matcher;
  if (name == "hop") return make_hop_matcher(registrar);
  if (name == "ncc" || name == "gradient_ncc") return make_ncc_matcher(map, config, options, registrar);
  if (name == "cfog") return make_cfog_matcher(map, config, options, registrar, std::move(map_cubes));
  if (name == "orb" || name == "sift") return make_feature_matcher(map, config, options);
  throw Error("localizer: matcher \"" + name + "\" is not one of: hop, cfog, ncc, gradient_ncc, orb, sift");
}

}  // namespace hopnav
