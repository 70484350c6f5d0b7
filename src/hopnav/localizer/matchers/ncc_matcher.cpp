// The template-matching baselines: normalised cross-correlation of grey
// levels ("ncc") or of a gradient signal ("gradient_ncc") in the coarse
// search square around the prediction.
#include "hopnav/localizer/matcher.hpp"
#include "hopnav/search/correlation_signal.hpp"
#include "hopnav/search/ncc_search.hpp"

namespace hopnav {
namespace {

class NccMatcher final : public Matcher {
 public:
  NccMatcher(const Map& map, const HopConfig& config, const LocalizerOptions& options, const Registrar& registrar)
      : map_(map),
        window_side_(config.hog.window),
        search_side_(config.search.coarse_side),
        options_(options),
        registrar_(registrar),
        gradient_(options.matcher == "gradient_ncc") {
    if (gradient_) {
      map_signal_ = correlation_image(map.grey(), options.gradient_signal, options.gradient_blur_px);
      map_signal_.setTo(0, map.valid() == 0);
    }
  }

  LocalMatch match_near(const RectifiedFrame& frame, cv::Point2d predicted) override {
    const cv::Mat& rectified = frame.image;
    const LocalizerOptions& o = options_;
    const cv::Rect middle = middle_window(rectified, window_side_);
    // The signal of the whole rectified frame, then its middle: the blur and
    // gradients at the window's edge see real neighbours, as in the map.
    const cv::Mat window =
        gradient_ ? correlation_image(rectified, o.gradient_signal, o.gradient_blur_px)(middle) : rectified(middle);
    const NccResult r = ncc_search(gradient_ ? map_signal_ : map_.grey(), window, registrar_.top_left_of(predicted),
                                   search_side_, o.ncc_min_score);
    LocalMatch m;
    m.level = SearchLevel::coarse;
    m.md = 1.0 - r.score;
    m.fixed = r.accepted;
    if (!m.fixed) m.refused = Reason::registration_match_weak;
    m.centre = registrar_.centre_of(r.top_left);  // a measurement only when fixed
    return m;
  }
  bool on_global_md_scale() const override { return false; }

 private:
  const Map& map_;
  const int window_side_, search_side_;
  const LocalizerOptions options_;
  const Registrar& registrar_;
  const bool gradient_;
  cv::Mat map_signal_;  // the map as gradient_ncc compares it
};

}  // namespace

std::unique_ptr<Matcher> make_ncc_matcher(const Map& map, const HopConfig& config, const LocalizerOptions& options,
                                          const Registrar& registrar) {
  return std::make_unique<NccMatcher>(map, config, options, registrar);
}

}  // namespace hopnav
