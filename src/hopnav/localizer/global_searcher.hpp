#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <opencv2/core.hpp>
#include <vector>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/frame/frame_rectifier.hpp"
#include "hopnav/geo/map.hpp"
#include "hopnav/localizer/matcher.hpp"
#include "hopnav/localizer/reasons.hpp"
#include "hopnav/search/registrar.hpp"

namespace hopnav {

// One global search (first fix, re-initialisation) of one frame: everything
// it needs, copied, so that it can run on another thread while the frames
// after it are tracked.
struct GlobalSearchRequest {
  std::uint64_t id = 0;         // the localiser's, one per request
  std::int64_t t_ns = 0;        // the searched frame's time
  RectifiedFrame frame;         // a deep copy
  int layout = 0;               // index into the localiser's HOG layouts
  cv::Point2d offset_px;        // window centre minus the point below the camera, map px
  cv::Point2d near_px;          // the vehicle's place it searches around (radius_px > 0)
  double radius_px = 0.0;       // 0: the whole map
  // The frame is also tried turned by each of these (degrees, counter-
  // clockwise on the image about its centre); the best verified wins.
  std::vector<double> turns_deg = {0.0};
  // ... and, unturned, as seen from each of these times its height above the
  // ground (scaled()): before a first fix the ground under the vehicle is
  // unknown, so a barometric height is off by the relief since take-off.
  std::vector<double> scales = {1.0};
};

// The rectified frame turned by `turn_deg` (counter-clockwise on the image)
// about its centre, the window's; the frame itself when 0.
RectifiedFrame turned(const RectifiedFrame& frame, double turn_deg);
// The rectified frame as rectified from `scale` times the height it was: its
// ground magnified by `scale` about the frame's centre (the window's).
RectifiedFrame scaled(const RectifiedFrame& frame, double scale);
// The height scales a search tries besides the frame's own, nearest first:
// 1 + k and 1 - k for every multiple k of step_percent up to reach_percent,
// none below min_scale.
std::vector<double> height_scales(double step_percent, double reach_percent, double min_scale);

// What it found, for the searched frame (the localiser moves it on by the
// flow to the frame that applies it).
struct GlobalSearchResult {
  std::uint64_t id = 0;
  bool fixed = false;           // the peak passed the tests: match is a measurement
  Reason reason = Reason::none;  // why not, when a test refused it (none: no peak at all)
  LocalMatch match;             // centre: the window's centre at the peak, map px
  cv::Point2d position_px;      // the vehicle's (match.centre minus the request's offset)
  double md = 1.0;              // the deciding distance (verification's where there is one)
  double psr = 0.0;
  double search_ms = 0.0;       // wall time of the search
  double turn_deg = 0.0;        // the request's turn that found it
  double scale = 1.0;           // ... and its height scale (the true height over the frame's)
  std::optional<cv::Point2d> peak;  // the vehicle's place at the search's peak, verified or not
};

// The global search with its acceptance tests, on registrars and matchers of
// its own (one per HOG layout), so that it shares no mutable state with the
// localiser's local searches: the particle search's RNG, the HOG tiles, the
// correlation's per-window energy cache stay on one thread each. A pure
// function of its request: the same request gives the same result on any
// thread, at any time.
class GlobalSearcher {
 public:
  using Request = GlobalSearchRequest;
  using Result = GlobalSearchResult;
  // `map_levels`: the map's levels without tile caches (CfogMapLevels::
  // without_cubes), whose own level the CFOG matcher verifies peaks on; null:
  // each matcher makes its own.
  GlobalSearcher(const Map& map, const HopConfig& config, const std::vector<HogOptions>& layouts,
                 std::shared_ptr<CfogMapLevels> map_levels = nullptr);
  GlobalSearcher(const GlobalSearcher&) = delete;
  GlobalSearcher& operator=(const GlobalSearcher&) = delete;

  GlobalSearchResult search(const GlobalSearchRequest& request);

 private:
  // One trial: the frame as given (turned or scaled), its window centre
  // `offset_px` from the vehicle.
  GlobalSearchResult search_turned(const GlobalSearchRequest& request, const RectifiedFrame& frame,
                                   cv::Point2d offset_px);
  // The layout's matcher test at a global peak (the window's centre there):
  // the map's own pixel's, or where that refuses a peak it placed, the
  // matched level's when it passes within global_levels_agree_px of it.
  LocalMatch verify(int layout, const RectifiedFrame& frame, cv::Point2d peak);
  double global_min_psr_;
  double global_levels_agree_px_;
  std::shared_ptr<SharedGlobalSearch> global_;  // one for every layout
  std::vector<std::unique_ptr<MatcherLayout>> layouts_;  // verifying on the map's own pixel
  // Per layout, the CFOG matcher on its matched level (cfog_halvings); null
  // where that is the map's own or the agreement is off.
  std::vector<std::unique_ptr<MatcherLayout>> matched_level_layouts_;
};

}  // namespace hopnav
