// Local search by the CFOG descriptor (features/cfog.hpp): the window's cube
// against the map's over the coarse search square around the prediction, the
// best similarity's sub-pixel place, accepted by its own score and PSR. It
// also verifies the global search's peaks, where the HOG MD across dates
// refuses right places (levir-2date: MD 0.8-1.0 at most right peaks).
#include <cmath>
#include <utility>

#include "hopnav/features/cfog.hpp"
#include "hopnav/features/cfog_map_cache.hpp"
#include "hopnav/localizer/matcher.hpp"
#include "hopnav/search/correlation_signal.hpp"
#include "hopnav/search/ncc_search.hpp"

namespace hopnav {
namespace {

// The second opinion's signal: unit gradient vectors after a Gaussian of this
// many px (the gradient NCC baseline's; docs/evaluation.md's crop table).
constexpr const char* kSecondOpinionSignal = "orientation";
constexpr double kSecondOpinionBlurPx = 2.0;
// The signal at a pixel depends on the image this far around it: the
// Gaussian's radius (OpenCV's kernel for a float image spans 4 sigmas each
// side) and the Sobel's pixel.
constexpr int kSecondOpinionReachPx = 9;

class CfogMatcher final : public Matcher {
 public:
  CfogMatcher(const Map& map, const HopConfig& config, const LocalizerOptions& options, const Registrar& registrar,
              std::shared_ptr<CfogMapCache> map_cubes)
      : map_(map),
        window_side_(config.hog.window),
        reach_px_(config.search.coarse_side / 2),
        options_(options.cfog),
        registrar_(registrar),
        map_cubes_(std::move(map_cubes)) {}

  LocalMatch match_near(const RectifiedFrame& frame, cv::Point2d predicted) override {
    LocalMatch m;
    m.level = SearchLevel::fine;
    m.refused = Reason::registration_search_off_map;
    // The frame's cube over the window and the neighbours its edge
    // gradients see (as in the map), not the whole rectified frame, which is
    // cut for the largest layout.
    const int border = cfog_reach_px(options_);
    const std::vector<cv::Mat> window =
        cfog_cube_within(frame.image, frame.covered, options_, middle_window(frame.image, window_side_));

    const cv::Point2d top_left = registrar_.top_left_of(predicted);
    // The map square every searched window lies in, plus the same neighbours.
    const cv::Rect wanted(static_cast<int>(std::lround(top_left.x)) - reach_px_ - border,
                          static_cast<int>(std::lround(top_left.y)) - reach_px_ - border,
                          window_side_ + 2 * (reach_px_ + border), window_side_ + 2 * (reach_px_ + border));
    const cv::Rect area = wanted & cv::Rect(0, 0, map_.width(), map_.height());
    if (area.width < window_side_ + 2 * border || area.height < window_side_ + 2 * border) return m;
    // The searched places: the square less the border its cube is made with.
    const cv::Rect inner(area.x + border, area.y + border, area.width - 2 * border, area.height - 2 * border);
    const std::vector<cv::Mat> search = map_cubes_ ? map_cubes_->cube(inner)
                                                   : cfog_cube_within(map_.grey(), map_.valid(), options_, inner);
    const CfogMatch r = cfog_match(search, window, options_);
    if (!r.found) return m;
    const cv::Point2d found(inner.x + r.top_left.x, inner.y + r.top_left.y);
    m.centre = registrar_.centre_of(found);
    m.md = 1.0 - r.score;
    m.psr = r.psr;
    m.covariance_px2 = r.covariance_px2;
    if (options_.min_score > 0.0) m.score_margin = r.score / options_.min_score - 1.0;
    // A peak on the square's border is no fix however it scores: the best
    // place may lie beyond (no second opinion either).
    if (r.on_edge) {
      m.refused = Reason::registration_match_on_search_edge;
      return m;
    }
    m.fixed = r.score >= options_.min_score && r.psr >= options_.min_psr;
    if (!m.fixed && options_.agree_px > 0.0 && r.score >= options_.agree_min_score &&
        r.psr >= options_.agree_min_psr) {
      m.fixed = second_opinion_agrees(frame, top_left, found);
      m.by_second_opinion = m.fixed;
    }
    m.refused = m.fixed                        ? Reason::none
                : r.score < options_.min_score ? Reason::registration_match_weak
                                               : Reason::registration_match_not_distinct;
    return m;
  }
  bool on_global_md_scale() const override { return false; }
  bool verifies_global_peaks() const override { return true; }

 private:
  // Whether the NCC of gradient orientation of the window, over the same
  // square around `predicted_top_left`, peaks within agree_px of CFOG's
  // `found` top-left and not on the square's edge (where a peak only says
  // the best place lies beyond it). The map's signal is made for the square
  // alone, so a large map costs nothing up front.
  bool second_opinion_agrees(const RectifiedFrame& frame, cv::Point2d predicted_top_left, cv::Point2d found) const {
    const cv::Rect middle = middle_window(frame.image, window_side_);
    // Where the raw frame does not reach, its edge is no edge of the ground.
    cv::Mat window = correlation_image(frame.image, kSecondOpinionSignal, kSecondOpinionBlurPx)(middle).clone();
    if (!frame.covered.empty()) window.setTo(0, frame.covered(middle) == 0);
    const int x0 = static_cast<int>(std::lround(predicted_top_left.x)) - reach_px_;
    const int y0 = static_cast<int>(std::lround(predicted_top_left.y)) - reach_px_;
    const int side = window_side_ + 2 * reach_px_;
    const cv::Rect wanted(x0 - kSecondOpinionReachPx, y0 - kSecondOpinionReachPx, side + 2 * kSecondOpinionReachPx,
                          side + 2 * kSecondOpinionReachPx);
    const cv::Rect cut = wanted & cv::Rect(0, 0, map_.width(), map_.height());
    if (cut.width < side || cut.height < side) return false;
    cv::Mat signal = correlation_image(map_.grey()(cut), kSecondOpinionSignal, kSecondOpinionBlurPx);
    if (!map_.valid().empty()) signal.setTo(0, map_.valid()(cut) == 0);
    // Its score is on another scale than CFOG's: only its place is asked.
    const NccResult r = ncc_search(signal, window, predicted_top_left - cv::Point2d(cut.tl()), 2 * reach_px_, -1.0);
    if (!r.accepted) return false;
    const cv::Point2d second = r.top_left + cv::Point2d(cut.tl());
    const cv::Point2d off = second - predicted_top_left;
    const double edge = reach_px_ - 1.0;
    return std::abs(off.x) < edge && std::abs(off.y) < edge && cv::norm(second - found) <= options_.agree_px;
  }

  const Map& map_;
  const int window_side_, reach_px_;
  const CfogOptions options_;
  const Registrar& registrar_;
  const std::shared_ptr<CfogMapCache> map_cubes_;  // null: each square cubed anew
};

}  // namespace

std::unique_ptr<Matcher> make_cfog_matcher(const Map& map, const HopConfig& config, const LocalizerOptions& options,
                                           const Registrar& registrar, std::shared_ptr<CfogMapCache> map_cubes) {
  return std::make_unique<CfogMatcher>(map, config, options, registrar, std::move(map_cubes));
}

}  // namespace hopnav
