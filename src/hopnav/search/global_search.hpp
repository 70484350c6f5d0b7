#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "hopnav/search/global_search_options.hpp"
#include "hopnav/search/map_pyramid.hpp"

namespace hopnav {

struct GlobalResult {
  bool found = false;     // false when no window position is fully on valid map
  cv::Point2d top_left;   // sub-pixel peak, full-resolution map px
  double score = -1.0;    // normalised cross-correlation at the peak, in [-1, 1]
  double psr = 0.0;       // (peak - sidelobe mean) / sidelobe std, on the coarse level
  int level = 0;          // pyramid halvings of the correlation
  cv::Mat confidence;     // CV_32F, NCC per window top-left at that level; -1: not searchable
};

// G = F (.) H*, coarse to fine. The map's spectrum (at the pyramid level) is
// computed once; each frame costs one forward transform per signal channel
// and one inverse. The correlation is normalised by the map's local energy
// under the window (integral images), so bright or high-contrast areas do not
// win by themselves. On a pyramid level, the best few peaks (options.candidates)
// are each refined at full resolution by the same normalised correlation over
// the pixels they stand for, and the best refined score wins; only those
// squares of the full-resolution map are read, so a large map costs the
// memory of its coarse level.
class GlobalSearch {
 public:
  // `stored`: levels of the map already halved (a map file's); the one the
  // search correlates is otherwise made from the whole map.
  GlobalSearch(const cv::Mat& map_grey, const cv::Mat& map_valid, GlobalSearchOptions options,
               const std::vector<PyramidLevel>& stored = {});

  // The halvings of the level it correlates on a map of this size.
  static int levels_for(cv::Size map, const GlobalSearchOptions& options);

  // frame_grey: 8-bit grey, north-up at map scale, not larger than the map.
  // Not thread-safe: the map's energy under a window is cached per frame size.
  // `allowed`: window top-lefts (full-resolution map px) the peak may take;
  // empty = the whole map.
  GlobalResult locate(const cv::Mat& frame_grey, cv::Rect allowed = cv::Rect());

  const GlobalSearchOptions& options() const { return options_; }
  int level() const { return level_; }

 private:
  // One resolution of the map, ready for correlation.
  struct Level {
    cv::Size size;
    cv::Size dft_size;
    std::vector<cv::Mat> spectra;      // per channel, CCS packed
    std::vector<cv::Mat> sums;         // integral of each channel
    std::vector<cv::Mat> sum_squares;  // integral of each channel squared
    cv::Mat invalid_count;             // integral of the invalid mask
    cv::Size cached_window;
    cv::Mat cached_inverse_energy;     // 1/sqrt(energy), 0 where not searchable
  };

  // The correlation signal of `grey`, an image of the map or frame halved
  // `halvings` times.
  std::vector<cv::Mat> channels(const cv::Mat& grey, int halvings) const;
  void prepare(Level& level, const cv::Mat& grey, const cv::Mat& valid, int halvings) const;
  static const cv::Mat& inverse_energy(Level& level, cv::Size window);
  // The same over a rectangle of window top-lefts, uncached.
  static cv::Mat inverse_energy_in(const Level& level, cv::Size window, cv::Rect out);
  cv::Mat correlate(Level& level, const std::vector<cv::Mat>& frame_channels, double* frame_energy) const;
  // The best coarse peaks, strongest first, at least a quarter frame apart.
  std::vector<cv::Point> candidates(const cv::Mat& confidence, const cv::Mat& searchable, cv::Size window) const;
  cv::Point2d refine(const cv::Mat& frame_grey, cv::Point2d coarse_top_left, double* score) const;

  GlobalSearchOptions options_;
  int level_ = 0;
  cv::Mat map_grey_;   // headers on the caller's map: the refinement reads squares of it
  cv::Mat map_valid_;
  Level full_;         // full resolution; prepared only when level_ == 0
  Level coarse_;       // the correlation level when level_ > 0
};

}  // namespace hopnav
