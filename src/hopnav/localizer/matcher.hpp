#pragma once
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/frame/frame_rectifier.hpp"
#include "hopnav/geo/map.hpp"
#include "hopnav/localizer/localizer_options.hpp"
#include "hopnav/localizer/reasons.hpp"
#include "hopnav/search/registrar.hpp"

namespace hopnav {
class CfogMapLevels;

// One local match of a rectified frame around the track's prediction.
struct LocalMatch {
  bool fixed = false;        // the matcher's own test passed: centre is a measurement
  Reason refused = Reason::none;  // why not, when not fixed
  cv::Point2d centre;        // map pixel of the window's centre
  SearchLevel level = SearchLevel::coarse;
  // The matcher's distance, 0 best: HOG MD, 1 - NCC peak, or the share of
  // feature matches the RANSAC homography rejects.
  double md = 1.0;
  double psr = std::numeric_limits<double>::quiet_NaN();  // peak-to-sidelobe ratio where the matcher has one
  // Of centre, px^2 (x east, y south), from the match itself; zero where the
  // matcher gives none (the localiser then uses a fixed sigma).
  cv::Matx22d covariance_px2 = cv::Matx22d::zeros();
  // How far the match's score is above the score it needs, as a share of
  // that score (0: at the threshold); NaN where the matcher says none.
  double score_margin = std::numeric_limits<double>::quiet_NaN();
  int evaluated = 0;         // particles the search scored (HOG)
  int inliers = 0;           // RANSAC inliers (features)
  // Fixed only because a second descriptor peaked at the same place (CFOG's
  // agree_px): a peak not distinct by itself, which the localiser takes only
  // where its prediction says the truth is in the square.
  bool by_second_opinion = false;
  // A global peak the map's own pixel refused, fixed because the matched
  // (halved) level passed it at the same place (CFOG's global_levels_agree_px).
  bool by_levels_agreeing = false;
};

// How the localiser registers a frame near its prediction: chosen once, from
// LocalizerOptions::matcher ("hop", and the baselines "ncc", "gradient_ncc",
// "orb", "sift"). The first fix and re-initialisations are always HOP's
// global search, so that every method starts from the same place.
class Matcher {
 public:
  virtual ~Matcher() = default;
  // `predicted`: the window centre's map pixel; the window is the middle of
  // the rectified frame.
  virtual LocalMatch match_near(const RectifiedFrame& frame, cv::Point2d predicted) = 0;
  // Its md is the global search's HOG MD: comparable with a re-initialisation's
  // and with the MD history, so the localiser's extra tests apply to it.
  virtual bool on_global_md_scale() const = 0;
  // A global search's peak is accepted by this matcher's own test around it
  // (a local match there) instead of the HOG MD at the peak.
  virtual bool verifies_global_peaks() const { return false; }
  // Its match takes a scale error between frame and map with it (a RANSAC
  // homography), so trying the frame at other heights adds nothing.
  virtual bool absorbs_scale() const { return false; }
};

// The one `options.matcher` names. `map` and `registrar` outlive it (the
// localiser owns both); `config` gives the window and search square.
// `map_levels`: the map's levels CFOG matches on, with their cubes kept
// between searches, shared by the layouts of one localiser (null: the
// matcher makes the level it needs and cubes each square anew).
std::unique_ptr<Matcher> make_matcher(const Map& map, const HopConfig& config, const LocalizerOptions& options,
                                      Registrar& registrar, std::shared_ptr<CfogMapLevels> map_levels = nullptr);

// The matchers; make_matcher picks one.
std::unique_ptr<Matcher> make_hop_matcher(Registrar& registrar);
std::unique_ptr<Matcher> make_ncc_matcher(const Map& map, const HopConfig& config, const LocalizerOptions& options,
                                          const Registrar& registrar);
std::unique_ptr<Matcher> make_cfog_matcher(const Map& map, const HopConfig& config, const LocalizerOptions& options,
                                           const Registrar& registrar, std::shared_ptr<CfogMapLevels> map_levels);
std::unique_ptr<Matcher> make_feature_matcher(const Map& map, const HopConfig& config,
                                              const LocalizerOptions& options);

// One HOG layout (matching_geometry.hpp) with a matcher of its own: the
// configuration with that layout as hog, its registrar and the matcher that
// refers to it. The localiser's local searches, the global searches and the
// height searches each hold one per layout, so that none shares mutable
// state with another thread's (the map's CFOG cube cache is thread-safe).
struct MatcherLayout {
  HopConfig config;
  std::unique_ptr<Registrar> registrar;
  std::unique_ptr<Matcher> matcher;  // refers to registrar
};
// `global`: a global search shared with the other layouts' registrars.
std::unique_ptr<MatcherLayout> make_matcher_layout(const Map& map, const HopConfig& config, const HogOptions& hog,
                                                   std::shared_ptr<CfogMapLevels> map_levels = nullptr,
                                                   std::shared_ptr<SharedGlobalSearch> global = nullptr);

// Where a local match puts the vehicle: the window's centre minus its
// offset from the point below the camera; NaN where the search found no peak.
cv::Point2d vehicle_at(const LocalMatch& match, cv::Point2d offset_px);

// The matched window (side w) in the middle of the rectified frame, whose
// margin holds the neighbours the window's edge gradients see.
cv::Rect middle_window(const cv::Mat& rectified, int w);

}  // namespace hopnav
