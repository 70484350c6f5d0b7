#pragma once
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/frame/frame_rectifier.hpp"
#include "hopnav/geo/map.hpp"
#include "hopnav/localizer/background_worker.hpp"
#include "hopnav/localizer/matcher.hpp"
#include "hopnav/localizer/uncertainty.hpp"
#include "hopnav/search/registrar.hpp"

namespace hopnav {
class CfogMapLevels;

// A frame whose local search failed, to be tried as seen from other heights
// above the ground (localizer.height_search_percent): everything the search
// needs, so that it can run beside the tracking like a global search.
struct HeightSearchRequest {
  std::uint64_t id = 0;           // the localiser's, one per request
  std::int64_t t_ns = 0;          // the searched frame's time
  RectifiedFrame frame;           // a copy (background), or the frame's own (inline); never written
  int layout = 0;                 // index into the localiser's HOG layouts
  cv::Point2d offset_px;          // window centre minus the point below the camera, map px
  double altitude_m = 0.0;        // the frame's height above the ground
  cv::Point2d track_px;           // the prediction the local search looked around
  cv::Matx22d track_covariance_m2 = cv::Matx22d::zeros();
  double prediction_sigmas = 3.0;  // a height's match lies within this many sigmas of the prediction
  double as_is_md = 1.0;          // the local search's own, at the frame's height
  cv::Point2d as_is_vehicle_px;   // ... and where it put the vehicle
  FixErrorSources sources;        // a fix's error sources but its match's
};

// The height that matched (a fix at the searched frame), if one did.
struct HeightSearchResult {
  std::uint64_t id = 0;
  bool fixed = false;
  double scale = 1.0;             // the height found, as a share of the frame's
  double altitude_m = 0.0;        // the frame's height above the ground it was searched at
  LocalMatch match;
  cv::Point2d vehicle_px;
  cv::Matx22d covariance_m2 = cv::Matx22d::zeros();
};

// The height search on matchers of its own (one per layout: the local
// searches' run on the registration thread meanwhile), sharing the map's
// CFOG cube cache, which is thread-safe. A pure function of its request.
class HeightSearcher {
 public:
  using Request = HeightSearchRequest;
  using Result = HeightSearchResult;

  HeightSearcher(const Map& map, const HopConfig& config, const std::vector<HogOptions>& layouts,
                 std::shared_ptr<CfogMapLevels> map_levels);
  HeightSearcher(const HeightSearcher&) = delete;
  HeightSearcher& operator=(const HeightSearcher&) = delete;

  HeightSearchResult search(const HeightSearchRequest& request);

 private:
  const Map& map_;
  LocalizerOptions options_;
  std::vector<std::unique_ptr<MatcherLayout>> layouts_;
};

// The height searches beside the tracking: submitted by a frame whose local
// search failed, applied by the next frame (its own thread, or the next
// frame's registration in the deterministic mode).
using HeightWorker = BackgroundWorker<HeightSearcher>;
extern template class BackgroundWorker<HeightSearcher>;

}  // namespace hopnav
