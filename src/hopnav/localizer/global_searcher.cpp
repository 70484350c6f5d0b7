#include "hopnav/localizer/global_searcher.hpp"

#include <chrono>
#include <opencv2/imgproc.hpp>
#include <optional>

namespace hopnav {

GlobalSearcher::GlobalSearcher(const Map& map, const HopConfig& config, const std::vector<HogOptions>& layouts)
    : global_min_psr_(config.localizer.global_min_psr),
      global_(std::make_shared<SharedGlobalSearch>(map, config.global)) {
  for (const HogOptions& hog : layouts) {
    auto layout = std::make_unique<Layout>();
    layout->config = config;
    layout->config.hog = hog;
    layout->registrar = std::make_unique<Registrar>(map, layout->config, cv::Rect(), global_);
    layout->matcher = make_matcher(map, layout->config, config.localizer, *layout->registrar);
    layouts_.push_back(std::move(layout));
  }
}

RectifiedFrame turned(const RectifiedFrame& frame, double turn_deg) {
  if (turn_deg == 0.0) return frame;
  const cv::Point2f centre((frame.image.cols - 1) / 2.0F, (frame.image.rows - 1) / 2.0F);
  const cv::Mat rotation = cv::getRotationMatrix2D(centre, turn_deg, 1.0);
  RectifiedFrame out;
  cv::warpAffine(frame.image, out.image, rotation, frame.image.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::warpAffine(frame.covered, out.covered, rotation, frame.covered.size(), cv::INTER_NEAREST, cv::BORDER_CONSTANT);
  return out;
}

GlobalSearchResult GlobalSearcher::search(const GlobalSearchRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  std::optional<GlobalSearchResult> best, first;
  for (double turn : request.turns_deg) {
    GlobalSearchResult r = search_turned(request, turned(request.frame, turn));
    r.turn_deg = turn;
    if (!first) first = r;
    // The turn whose verified peak stands out most from its surface.
    if (r.fixed && (!best || r.psr > best->psr)) best = r;
  }
  GlobalSearchResult out = best ? *best : *first;
  out.search_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

GlobalSearchResult GlobalSearcher::search_turned(const GlobalSearchRequest& request, const RectifiedFrame& frame) {
  GlobalSearchResult out;
  out.id = request.id;
  Layout& layout = *layouts_.at(static_cast<size_t>(request.layout));
  Matcher& matcher = *layout.matcher;
  const auto done = [&]() { return out; };
  // A matcher that verifies the peak itself needs no HOG MD there.
  const Registration r = layout.registrar->locate_global(frame.image, request.near_px + request.offset_px,
                                                         request.radius_px, !matcher.verifies_global_peaks());
  out.md = r.md;
  out.psr = r.psr;
  out.match.level = SearchLevel::global;
  if (!(matcher.verifies_global_peaks() ? r.found : r.fixed)) return done();
  if (r.psr < global_min_psr_) {
    out.reason = Reason::global_fix_weak_psr;
    return done();
  }
  if (!matcher.verifies_global_peaks()) {
    out.match.fixed = true;  // no covariance of its own: the fixed sigma
    out.match.centre = r.centre;
    out.match.md = r.md;
    out.match.psr = r.psr;
  } else {
    // The matcher's own test at the peak decides, and its place is the fix.
    out.match = matcher.match_near(frame, r.centre);
    out.md = out.match.md;
    out.psr = out.match.psr;
    if (!out.match.fixed) {
      out.reason = Reason::global_peak_not_verified;
      return done();
    }
  }
  out.match.level = SearchLevel::global;
  out.fixed = true;
  out.position_px = out.match.centre - request.offset_px;
  return done();
}

}  // namespace hopnav
