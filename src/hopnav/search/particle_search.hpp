#pragma once
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "hopnav/features/descriptor_distance.hpp"
#include "hopnav/features/hog_tile_cache.hpp"
#include "hopnav/search/particle_search_options.hpp"
#include "hopnav/search/search_scores.hpp"

namespace hopnav {

enum class SearchLevel { coarse, fine, global, none };
std::string to_string(SearchLevel level);

struct SearchResult {
  bool accepted = false;     // MD <= tau_d at the deciding level
  SearchLevel level = SearchLevel::none;  // the level that decided (last tried if none did)
  cv::Point2d top_left;      // estimated window top-left (map px); the prediction if rejected
  cv::Point2d best_top_left; // the best candidate of the deciding level, accepted or not
  double md = 1.0;           // at the deciding level
  double psr = 0.0;
  double coarse_md = 1.0;
  double fine_md = 1.0;      // 1 when the fine level did not run
  int evaluated = 0;         // particles evaluated over all levels
};

// Registers a frame descriptor near a predicted window position, exactly as
// the paper: N particles on the Delta_c grid of an s_c square around the
// prediction; if their minimum distance exceeds tau_d, every node of the s_f
// square (step Delta_f) around the prediction; if that fails too, an outlier
// (the prediction stands). Not thread-safe (it owns the particle RNG).
class ParticleSearch {
 public:
  ParticleSearch(HogTileCache& table, ParticleSearchOptions options);

  SearchResult search(const FrameDescriptor& frame_descriptor, cv::Point2d predicted_top_left);

  const ParticleSearchOptions& options() const { return options_; }

 private:
  // Not const: evaluating may build a HOG tile.
  std::vector<Particle> evaluate(const std::vector<cv::Point>& nodes,
                                 const FrameDescriptor& frame);
  std::vector<cv::Point> grid_nodes(cv::Point centre, int side, int step) const;
  cv::Point2d refine_subpixel(cv::Point best, int step, const FrameDescriptor& frame,
                              double* md, int* evaluated);

  HogTileCache& table_;
  ParticleSearchOptions options_;
  std::mt19937 rng_;
};

}  // namespace hopnav
