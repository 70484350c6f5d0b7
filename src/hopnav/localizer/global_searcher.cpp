#include "hopnav/localizer/global_searcher.hpp"

#include <chrono>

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

GlobalSearchResult GlobalSearcher::search(const GlobalSearchRequest& request) {
  const auto start = std::chrono::steady_clock::now();
  GlobalSearchResult out;
  out.id = request.id;
  Layout& layout = *layouts_.at(static_cast<size_t>(request.layout));
  Matcher& matcher = *layout.matcher;
  const auto done = [&]() {
    out.search_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return out;
  };
  // A matcher that verifies the peak itself needs no HOG MD there.
  const Registration r = layout.registrar->locate_global(request.frame.image, request.near_px + request.offset_px,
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
    out.match = matcher.match_near(request.frame, r.centre);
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
