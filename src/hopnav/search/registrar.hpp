#pragma once
#include <memory>
#include <opencv2/core.hpp>
#include <optional>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/features/hog_tile_cache.hpp"
#include "hopnav/features/window_descriptor.hpp"
#include "hopnav/geo/map.hpp"
#include "hopnav/search/global_search.hpp"
#include "hopnav/search/particle_search.hpp"

namespace hopnav {

// One registered frame, in map pixels and geographic coordinates.
struct Registration {
  bool fixed = false;        // MD <= tau_d: the position is a measurement
  bool found = false;        // global: the correlation had a peak (centre is it)
  SearchLevel level = SearchLevel::none;
  cv::Point2d centre;        // map pixel of the frame window's centre
  LatLon position;           // the same, lat/lon
  cv::Point2d best_centre;   // best candidate even when rejected (diagnostics)
  double md = 1.0;           // HOG distance at the decision (for global: at the peak)
  double psr = 0.0;          // particle PSR; for global, the correlation PSR
  int evaluated = 0;         // particles (0 for global)
};

// The whole-map correlation, built on first use (it costs the map's FFT) and
// shared by the registrars of one map's HOG layouts: it serves any window size.
class SharedGlobalSearch {
 public:
  SharedGlobalSearch(const Map& map, GlobalSearchOptions options) : map_(map), options_(std::move(options)) {}
  GlobalSearch& get() {
    if (!search_) search_ = std::make_unique<GlobalSearch>(map_.grey(), map_.valid(), options_, map_.levels());
    return *search_;
  }

 private:
  const Map& map_;
  GlobalSearchOptions options_;
  std::unique_ptr<GlobalSearch> search_;
};

// Registers already north-up, map-scale frames on a map: locally around a
// prediction (particle search) or over the whole map (FFT correlation). The
// frame's centre window (hog.window square) is what is matched.
class Registrar {
 public:
  // `table_area`: restrict the HOG table to a part of the map (empty: all).
  // `global`: a global search shared with other registrars (none: its own).
  Registrar(const Map& map, const HopConfig& config, cv::Rect table_area = cv::Rect(),
            std::shared_ptr<SharedGlobalSearch> global = nullptr);

  Registration locate_near(const cv::Mat& frame_grey, cv::Point2d predicted_centre);
  // Whole map, or (radius_px > 0) only window centres within radius_px of `near`.
  // `hog_md` false: no HOG MD at the peak (md 1, not fixed) for a caller that
  // verifies the peak its own way; it spares building the HOG table there
  // (0.6 s for the demo map's, on the first search).
  Registration locate_global(const cv::Mat& frame_grey, cv::Point2d near = {}, double radius_px = 0.0,
                             bool hog_md = true);

  HogTileCache& table() { return table_; }
  const HogTileCache& table() const { return table_; }
  // Top-left of the window whose centre is `centre`, and back.
  cv::Point2d top_left_of(cv::Point2d centre) const;
  cv::Point2d centre_of(cv::Point2d top_left) const;

 private:
  FrameDescriptor frame_descriptor(const cv::Mat& frame_grey) const;
  cv::Mat frame_window(const cv::Mat& frame_grey) const;

  const Map& map_;
  HopConfig config_;
  HogTileCache table_;
  WindowDescriptor frame_hog_;  // the frame side of every distance
  ParticleSearch search_;
  std::shared_ptr<SharedGlobalSearch> global_;
};

}  // namespace hopnav
