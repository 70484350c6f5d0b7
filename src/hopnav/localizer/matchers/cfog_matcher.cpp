// Local search by the CFOG descriptor (features/cfog.hpp): the window's cube
// against the map's over the coarse search square around the prediction, the
// best similarity's sub-pixel place, accepted by its own score and PSR. It
// also verifies the global search's peaks, where the HOG MD across dates
// refuses right places (levir-2date: MD 0.8-1.0 at most right peaks).
#include <algorithm>
#include <cmath>
#include <utility>

#include "hopnav/features/cfog.hpp"
#include "hopnav/localizer/cfog_map_levels.hpp"
#include "hopnav/search/map_pyramid.hpp"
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
              std::shared_ptr<CfogMapLevels> levels)
      : map_(map),
        window_side_(config.hog.window),
        reach_px_(config.search.coarse_side / 2),
        options_(options.cfog),
        registrar_(registrar),
        halvings_(cfog_halvings(window_side_, map.px_per_m(), options.cfog)),
        levels_(levels && levels->has(halvings_)
                    ? std::move(levels)
                    : std::make_shared<CfogMapLevels>(map, options.cfog, std::vector<int>{halvings_}, false)),
        level_(levels_->level(halvings_)),
        min_score_(halvings_ > 0 ? options.cfog.halved_min_score : options.cfog.min_score),
        agree_min_score_(halvings_ > 0 ? std::max(options.cfog.agree_min_score, options.cfog.halved_min_score)
                                       : options.cfog.agree_min_score) {}

  LocalMatch match_near(const RectifiedFrame& frame, cv::Point2d predicted) override {
    LocalMatch m;
    m.level = SearchLevel::fine;
    m.refused = Reason::registration_search_off_map;
    const int scale = 1 << halvings_;
    const int side = window_side_ / scale;
    const int reach = reach_px_ / scale;
    // The frame's cube over the window and the neighbours its edge
    // gradients see (as in the map), not the whole rectified frame, which is
    // cut for the largest layout; on the matched level, whose pixel (i, j)
    // is the frame's (scale i, scale j) + cut.tl().
    const int border = cfog_reach_px(options_);
    const cv::Rect middle = middle_window(frame.image, window_side_);
    const FrameLevel at = frame_level(frame, middle, border);
    // Where the level's window starts in the frame: up to a pixel of the
    // frame's own level after the middle window (the level's pixels fall on
    // every scale-th one).
    const cv::Point window_tl((middle.x - at.origin.x + scale - 1) / scale, (middle.y - at.origin.y + scale - 1) / scale);
    const cv::Point2d shift(at.origin.x + scale * window_tl.x - middle.x, at.origin.y + scale * window_tl.y - middle.y);
    const std::vector<cv::Mat> window =
        cfog_cube_within(at.grey, at.covered, options_, cv::Rect(window_tl, cv::Size(side, side)));

    // The map square every searched window lies in, plus the same neighbours.
    const cv::Point2d top_left = registrar_.top_left_of(predicted);
    const cv::Point2d expected = (top_left + shift) * (1.0 / scale);
    const cv::Rect wanted(static_cast<int>(std::lround(expected.x)) - reach - border,
                          static_cast<int>(std::lround(expected.y)) - reach - border, side + 2 * (reach + border),
                          side + 2 * (reach + border));
    const cv::Rect area = wanted & cv::Rect(0, 0, level_.grey.cols, level_.grey.rows);
    if (area.width < side + 2 * border || area.height < side + 2 * border) return m;
    // The searched places: the square less the border its cube is made with.
    const cv::Rect inner(area.x + border, area.y + border, area.width - 2 * border, area.height - 2 * border);
    const std::vector<cv::Mat> search =
        level_.cubes ? level_.cubes->cube(inner) : cfog_cube_within(level_.grey, level_.valid, options_, inner);
    const CfogMatch r = cfog_match(search, window, options_);
    if (!r.found) return m;
    // Back on the map's own level: the window's top-left there.
    const cv::Point2d found = (cv::Point2d(inner.tl()) + r.top_left) * static_cast<double>(scale) - shift;
    m.centre = registrar_.centre_of(found);
    m.md = 1.0 - r.score;
    m.psr = r.psr;
    m.covariance_px2 = r.covariance_px2 * static_cast<double>(scale * scale);
    if (min_score_ > 0.0) m.score_margin = r.score / min_score_ - 1.0;
    // A peak on the square's border is no fix however it scores: the best
    // place may lie beyond (no second opinion either).
    if (r.on_edge) {
      m.refused = Reason::registration_match_on_search_edge;
      return m;
    }
    m.fixed = r.score >= min_score_ && r.psr >= options_.min_psr;
    if (!m.fixed && options_.agree_px > 0.0 && r.score >= agree_min_score_ &&
        r.psr >= options_.agree_min_psr) {
      m.fixed = second_opinion_agrees(frame, top_left, found);
      m.by_second_opinion = m.fixed;
    }
    m.refused = m.fixed                        ? Reason::none
                : r.score < min_score_ ? Reason::registration_match_weak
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

  // The part of a rectified frame a window's cube needs, on the matched level.
  struct FrameLevel {
    cv::Mat grey, covered;  // covered may be empty (all covered) at the map's own level
    cv::Point origin;  // the frame pixel of the level's (0, 0)
  };
  FrameLevel frame_level(const RectifiedFrame& frame, cv::Rect middle, int border) const {
    if (halvings_ == 0) return {frame.image, frame.covered, {0, 0}};
    // Beyond the window's cube reach, the halvings' own support (pyrDown's
    // 2 px a halving) and the cut's edge, which they treat as an image edge.
    const int scale = 1 << halvings_;
    const int margin = scale * (border + kCutMarginPx);
    cv::Rect cut(middle.x - margin, middle.y - margin, middle.width + 2 * margin, middle.height + 2 * margin);
    // An origin on every scale-th pixel keeps the levels' pixels on the frame's.
    cut.x = std::max(0, cut.x / scale * scale);
    cut.y = std::max(0, cut.y / scale * scale);
    cut &= cv::Rect(0, 0, frame.image.cols, frame.image.rows);
    // A frame without a coverage mask is covered everywhere; the halving wants one.
    const cv::Mat covered = frame.covered.empty() ? cv::Mat(cut.size(), CV_8U, cv::Scalar(255)) : frame.covered(cut);
    const PyramidLevel halved = halve_map(frame.image(cut), covered, halvings_);
    return {halved.grey, halved.valid, cut.tl()};
  }
  // Pixels of the matched level beyond the cube's reach that a frame's cut
  // keeps: pyrDown's kernel reach and the margin its edge handling spoils.
  static constexpr int kCutMarginPx = 4;

  const Map& map_;
  const int window_side_, reach_px_;
  const CfogOptions options_;
  const Registrar& registrar_;
  const int halvings_;  // the window is matched on the map halved this often
  const std::shared_ptr<CfogMapLevels> levels_;
  const CfogMapLevels::Level& level_;
  // The scores a match on that level needs, by itself and with the second opinion.
  const double min_score_, agree_min_score_;
};

}  // namespace

std::unique_ptr<Matcher> make_cfog_matcher(const Map& map, const HopConfig& config, const LocalizerOptions& options,
                                           const Registrar& registrar, std::shared_ptr<CfogMapLevels> map_levels) {
  return std::make_unique<CfogMatcher>(map, config, options, registrar, std::move(map_levels));
}

}  // namespace hopnav
