#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "hopnav/search/global_search_options.hpp"

namespace hopnav {

struct GlobalResult {
  bool found = false;     // false when no window position is fully on valid map
  cv::Point2d top_left;   // sub-pixel peak of the confidence map (map px)
  double score = -1.0;    // normalised cross-correlation at the peak, in [-1, 1]
  double psr = 0.0;       // (peak - sidelobe mean) / sidelobe std
  cv::Mat confidence;     // CV_32F, NCC per window top-left; -1 where not searchable
};

// G = F (.) H*: the map's spectrum is computed once; each frame costs one
// forward transform per signal channel and one inverse. The correlation is
// normalised by the local energy of the map under the window (integral
// images), so bright or high-contrast areas do not win by themselves.
class GlobalSearch {
 public:
  GlobalSearch(const cv::Mat& map_grey, const cv::Mat& map_valid, GlobalSearchOptions options);

  // frame_grey: 8-bit grey, north-up at map scale, not larger than the map.
  GlobalResult locate(const cv::Mat& frame_grey) const;

  const GlobalSearchOptions& options() const { return options_; }

 private:
  std::vector<cv::Mat> channels(const cv::Mat& grey) const;

  GlobalSearchOptions options_;
  cv::Size map_size_;
  cv::Size dft_size_;
  std::vector<cv::Mat> map_spectra_;      // one per channel, CCS packed
  std::vector<cv::Mat> map_sum_;          // integral of each channel
  std::vector<cv::Mat> map_sum_squares_;  // integral of each channel squared
  cv::Mat invalid_count_;                 // integral of the invalid mask
};

}  // namespace hopnav
