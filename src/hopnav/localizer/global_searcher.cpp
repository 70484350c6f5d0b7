#include "hopnav/localizer/global_searcher.hpp"

#include <chrono>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "hopnav/features/cfog.hpp"

namespace hopnav {
namespace {
// Two turns' peaks at the same place: within 3 % of the frame's side (6 px
// of a 192-px window's frame), at least 4 px.
constexpr double kAgreeShare = 0.03;
constexpr double kMinAgreePx = 4.0;
}  // namespace

GlobalSearcher::GlobalSearcher(const Map& map, const HopConfig& config, const std::vector<HogOptions>& layouts,
                               std::shared_ptr<CfogMapLevels> map_levels)
    : global_min_psr_(config.localizer.global_min_psr),
      global_levels_agree_px_(config.localizer.cfog.global_levels_agree_px),
      global_(std::make_shared<SharedGlobalSearch>(map, config.global)) {
  // A global peak is a square that may not hold the truth at all, the case
  // where a halved level lets more wrong places pass (LEVIR crops: 8 of 500
  // against 1 at the map's own pixel): its peaks are verified there, and on
  // the matched level too where the layout has one (verify()).
  HopConfig verified_on_own_pixel = config;
  verified_on_own_pixel.localizer.cfog.min_matched_window_px = 0;
  const CfogOptions& cfog = config.localizer.cfog;
  const bool on_levels = config.localizer.matcher == "cfog" && cfog.global_levels_agree_px > 0.0;
  for (const HogOptions& hog : layouts) {
    layouts_.push_back(make_matcher_layout(map, verified_on_own_pixel, hog, map_levels, global_));
    const bool halved = on_levels && cfog_halvings(hog.window, map.px_per_m(), cfog) > 0;
    matched_level_layouts_.push_back(halved ? make_matcher_layout(map, config, hog, map_levels, global_) : nullptr);
  }
}

namespace {
// The frame and its coverage turned and magnified about the frame's centre.
RectifiedFrame about_centre(const RectifiedFrame& frame, double turn_deg, double scale) {
  const cv::Point2f centre((frame.image.cols - 1) / 2.0F, (frame.image.rows - 1) / 2.0F);
  const cv::Mat warp = cv::getRotationMatrix2D(centre, turn_deg, scale);
  RectifiedFrame out;
  cv::warpAffine(frame.image, out.image, warp, frame.image.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::warpAffine(frame.covered, out.covered, warp, frame.covered.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT);
  return out;
}
}  // namespace

RectifiedFrame turned(const RectifiedFrame& frame, double turn_deg) {
  return turn_deg == 0.0 ? frame : about_centre(frame, turn_deg, 1.0);
}

RectifiedFrame scaled(const RectifiedFrame& frame, double scale) {
  return scale == 1.0 ? frame : about_centre(frame, 0.0, scale);
}

std::vector<double> height_scales(double step_percent, double reach_percent, double min_scale) {
  std::vector<double> scales;
  const double step = step_percent / 100.0;
  const double reach = reach_percent / 100.0 + 1e-9;
  for (double k = step; reach_percent > 0.0 && k <= reach; k += step) {
    for (const double scale : {1.0 + k, 1.0 - k}) {
      if (scale >= min_scale) scales.push_back(scale);
    }
  }
  return scales;
}

GlobalSearchResult GlobalSearcher::search(const GlobalSearchRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  const auto timed = [&](GlobalSearchResult r) {
    r.search_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return r;
  };
  // The frame as it comes first: turns are tried only when it fails, and
  // heights only when the turns fail too, so that a frame the search already
  // places is not given more chances to be wrong (an AHRS's heading is off on
  // every flight, the ground under the vehicle only over relief).
  const GlobalSearchResult as_is = search_turned(request, request.frame, request.offset_px);
  if (as_is.fixed) return timed(as_is);
  std::vector<GlobalSearchResult> tried;
  // Each turn or height is one more draw at a wrong place that passes the
  // tests: such a fix stands only where another trial's peak (verified or
  // not, the frame as it came included) lies at the same place, as the right
  // place's does under a turn of a few degrees or a neighbouring height and a
  // wrong place's seldom does. The most distinct of those wins.
  const double agree_px = std::max(kMinAgreePx, kAgreeShare * request.frame.image.cols);
  const auto agreed = [&](const GlobalSearchResult& r) {
    if (as_is.peak && cv::norm(*as_is.peak - r.position_px) <= agree_px) return true;
    for (const auto& other : tried) {
      if (&other != &r && other.peak && cv::norm(*other.peak - r.position_px) <= agree_px) return true;
    }
    return false;
  };
  const auto best_from = [&](size_t first) -> std::optional<GlobalSearchResult> {
    const GlobalSearchResult* best = nullptr;
    for (size_t i = first; i < tried.size(); ++i) {
      const GlobalSearchResult& r = tried[i];
      if (r.fixed && agreed(r) && (!best || r.psr > best->psr)) best = &r;
    }
    if (!best) return std::nullopt;
    return *best;
  };
  for (double turn : request.turns_deg) {
    if (turn == 0.0) continue;
    GlobalSearchResult r = search_turned(request, turned(request.frame, turn), request.offset_px);
    r.turn_deg = turn;
    tried.push_back(r);
  }
  if (const auto turned_fix = best_from(0)) return timed(*turned_fix);
  const size_t first_height = tried.size();
  for (double scale : request.scales) {
    if (scale == 1.0) continue;
    // The window's centre is scale times as far from the vehicle at that height.
    GlobalSearchResult r = search_turned(request, scaled(request.frame, scale), request.offset_px * scale);
    r.scale = scale;
    tried.push_back(r);
  }
  if (const auto height_fix = best_from(first_height)) return timed(*height_fix);
  return timed(as_is);
}

GlobalSearchResult GlobalSearcher::search_turned(const GlobalSearchRequest& request, const RectifiedFrame& frame,
                                                 cv::Point2d offset_px) {
  GlobalSearchResult out;
  out.id = request.id;
  MatcherLayout& layout = *layouts_.at(static_cast<size_t>(request.layout));
  Matcher& matcher = *layout.matcher;
  // A matcher that verifies the peak itself needs no HOG MD there.
  const Registration r = layout.registrar->locate_global(frame.image, request.near_px + offset_px,
                                                         request.radius_px, !matcher.verifies_global_peaks());
  out.md = r.md;
  out.psr = r.psr;
  out.match.level = SearchLevel::global;
  if (r.found) out.peak = r.centre - offset_px;
  if (!(matcher.verifies_global_peaks() ? r.found : r.fixed)) return out;
  if (r.psr < global_min_psr_) {
    out.reason = Reason::global_fix_weak_psr;
    return out;
  }
  if (!matcher.verifies_global_peaks()) {
    out.match.fixed = true;  // no covariance of its own: the fixed sigma
    out.match.centre = r.centre;
    out.match.md = r.md;
    out.match.psr = r.psr;
  } else {
    // The matcher's own test at the peak decides, and its place is the fix.
    out.match = verify(request.layout, frame, r.centre);
    out.md = out.match.md;
    out.psr = out.match.psr;
    if (!out.match.fixed) {
      out.reason = Reason::global_peak_not_verified;
      return out;
    }
  }
  out.match.level = SearchLevel::global;
  out.fixed = true;
  out.position_px = out.match.centre - offset_px;
  return out;
}

LocalMatch GlobalSearcher::verify(int layout, const RectifiedFrame& frame, cv::Point2d peak) {
  const size_t i = static_cast<size_t>(layout);
  const LocalMatch own = layouts_.at(i)->matcher->match_near(frame, peak);
  const std::unique_ptr<MatcherLayout>& matched_level = matched_level_layouts_.at(i);
  // Only a peak the own pixel placed and refused for its score or its
  // distinctness can be vouched for: one on the square's edge or off the
  // map was not placed at all.
  const bool placed = own.refused == Reason::registration_match_weak ||
                      own.refused == Reason::registration_match_not_distinct;
  if (own.fixed || !matched_level || !placed) return own;
  // The matched level's test passed at the place where the finer level's
  // best lies too: two levels, each with detail the other lacks, agreeing.
  // Where one level's peak is a look-alike the other's best is seldom there.
  LocalMatch coarse = matched_level->matcher->match_near(frame, peak);
  if (!coarse.fixed || cv::norm(coarse.centre - own.centre) > global_levels_agree_px_) return own;
  coarse.by_levels_agreeing = true;
  return coarse;
}

}  // namespace hopnav
