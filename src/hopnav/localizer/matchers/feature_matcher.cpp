// The keypoint baselines ("orb", "sift"): descriptor matches and a RANSAC
// homography from the frame window to the map square around the prediction.
#include "hopnav/localizer/matcher.hpp"
#include "hopnav/search/feature_search.hpp"

namespace hopnav {
namespace {

FeatureSearchOptions with_detector(FeatureSearchOptions f, const std::string& detector) {
  f.detector = detector;
  return f;
}

class FeatureMatcher final : public Matcher {
 public:
  FeatureMatcher(const Map& map, const HopConfig& config, const LocalizerOptions& options)
      : map_(map),
        window_side_(config.hog.window),
        search_side_(config.search.coarse_side),
        search_(with_detector(options.features, options.matcher)) {}

  LocalMatch match_near(const RectifiedFrame& frame, cv::Point2d predicted) override {
    const cv::Mat& rectified = frame.image;
    const cv::Rect middle = middle_window(rectified, window_side_);
    const FeatureResult r = search_.locate(map_.grey(), rectified(middle), predicted, search_side_);
    LocalMatch m;
    m.level = SearchLevel::coarse;
    m.md = r.matches > 0 ? 1.0 - static_cast<double>(r.inliers) / r.matches : 1.0;
    m.inliers = r.inliers;
    m.fixed = r.accepted;
    if (!m.fixed) m.refused = Reason::registration_match_weak;
    if (r.accepted) m.centre = r.centre;
    return m;
  }
  bool on_global_md_scale() const override { return false; }
  bool absorbs_scale() const override { return true; }

 private:
  const Map& map_;
  const int window_side_, search_side_;
  FeatureSearch search_;
};

}  // namespace

std::unique_ptr<Matcher> make_feature_matcher(const Map& map, const HopConfig& config,
                                              const LocalizerOptions& options) {
  return std::make_unique<FeatureMatcher>(map, config, options);
}

}  // namespace hopnav
