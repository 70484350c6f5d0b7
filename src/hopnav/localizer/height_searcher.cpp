#include "hopnav/localizer/height_searcher.hpp"

#include <algorithm>
#include <cmath>

#include "hopnav/localizer/background_worker.hpp"
#include "hopnav/localizer/global_searcher.hpp"
#include "hopnav/search/parabola.hpp"

namespace hopnav {
namespace {
// Two heights' local peaks at the same place: within this share of the
// window's side (8 px of a 192-px window), at least 4 px.
constexpr double kHeightAgreeShare = 0.04;
constexpr double kMinHeightAgreePx = 4.0;
// The smallest height a search tries, as a share of the frame's.
constexpr double kMinHeightScale = 0.3;
}  // namespace

HeightSearcher::HeightSearcher(const Map& map, const HopConfig& config, const std::vector<HogOptions>& layouts,
                               std::shared_ptr<CfogMapLevels> map_levels)
    : map_(map), options_(config.localizer) {
  for (const HogOptions& hog : layouts) layouts_.push_back(make_matcher_layout(map, config, hog, map_levels));
}

HeightSearchResult HeightSearcher::search(const HeightSearchRequest& request) {
  struct Trial {
    double scale;
    LocalMatch match;
    cv::Point2d vehicle_px;  // where the match puts the vehicle
  };
  HeightSearchResult out;
  out.id = request.id;
  out.altitude_m = request.altitude_m;
  const MatcherLayout& layout = *layouts_.at(static_cast<size_t>(request.layout));
  Matcher& matcher = *layout.matcher;
  const double px_per_m = map_.px_per_m();
  std::vector<Trial> trials;
  // The height the frame came with: the local search's own result.
  LocalMatch as_is;
  as_is.md = request.as_is_md;
  trials.push_back({1.0, as_is, request.as_is_vehicle_px});
  const double step = options_.height_search_step_percent / 100.0;  // between neighbouring heights
  for (const double scale :
       height_scales(options_.height_search_step_percent, options_.height_search_percent, kMinHeightScale)) {
    // The window's centre lies offset_px from the point below the camera
    // at the frame's height: scale times as far at this one.
    const cv::Point2d offset = request.offset_px * scale;
    const LocalMatch r = matcher.match_near(scaled(request.frame, scale), request.track_px + offset);
    trials.push_back({scale, r, vehicle_at(r, offset)});
  }
  const auto covariance_of = [&](const LocalMatch& match) {
    FixErrorSources sources = request.sources;
    sources.match_px2 = match.covariance_px2;
    sources.score_margin = match.score_margin;
    return fix_covariance_m2(sources, px_per_m, options_.uncertainty, options_.fix_sigma_px);
  };
  // Each height is one more draw at a wrong place that passes the matcher's
  // test: the match stands only where a neighbouring height's peak (passed or
  // not) lies at the same place, as the right place's does and a wrong
  // place's seldom does.
  const double agree_px = std::max(kMinHeightAgreePx, kHeightAgreeShare * layout.config.hog.window);
  const auto neighbour = [&](const Trial& t, double scale) -> const Trial* {
    for (const Trial& other : trials) {
      if (std::abs(other.scale - scale) < step / 2 && &other != &t) return &other;
    }
    return nullptr;
  };
  const auto agreed = [&](const Trial& t) {
    for (const double side : {-step, step}) {
      const Trial* n = neighbour(t, t.scale + side);
      if (n && std::isfinite(n->vehicle_px.x) && cv::norm(n->vehicle_px - t.vehicle_px) <= agree_px) return true;
    }
    return false;
  };
  // And, as a frame after a fix, near the flow's prediction.
  const auto predicted = [&](const Trial& t) {
    const cv::Point2d off_m = (t.vehicle_px - request.track_px) * (1.0 / px_per_m);
    return within_sigmas(off_m, request.track_covariance_m2 + covariance_of(t.match), request.prediction_sigmas);
  };
  // And matching better than the frame at its own height did: a height that
  // passes the test only by its PSR while scoring lower is no evidence that
  // the height is off.
  // And scoring better than both its neighbours: a minimum between two
  // heights tried. At the end of the range the best height may lie beyond
  // it, as the best place may beyond a search square's border, and such a
  // height is no measurement (clean levir-low, flat ground: both heights
  // found at +20 % were 19-24 % off; the four found inside the range lay
  // within 3.3 % of the truth). Nor is one whose neighbour scores better
  // without passing the test: it lies on the slope towards that neighbour.
  const auto minimum = [&](const Trial& t) {
    const Trial* below = neighbour(t, t.scale - step);
    const Trial* above = neighbour(t, t.scale + step);
    return below && above && t.match.md < below->match.md && t.match.md < above->match.md;
  };
  const double as_is_md = trials.front().match.md;
  const Trial* best = nullptr;
  for (const Trial& t : trials) {
    if (t.scale != 1.0 && t.match.fixed && t.match.md < as_is_md && minimum(t) && agreed(t) && predicted(t) &&
        (!best || t.match.md < best->match.md)) {
      best = &t;
    }
  }
  if (!best) return out;
  // Between its neighbours' scores, which bend up around it.
  const double scale = best->scale + step * parabola_vertex_offset(neighbour(*best, best->scale - step)->match.md,
                                                                   best->match.md,
                                                                   neighbour(*best, best->scale + step)->match.md);
  out.fixed = true;
  out.scale = scale;
  out.match = best->match;
  out.vehicle_px = best->vehicle_px;
  out.covariance_m2 = covariance_of(best->match);
  return out;
}

template class BackgroundWorker<HeightSearcher>;

}  // namespace hopnav
