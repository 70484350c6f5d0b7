#pragma once
#include <opencv2/core.hpp>

namespace hopnav {

struct NccResult {
  bool accepted = false;
  cv::Point2d top_left;  // the best place, sub-pixel, map px (the prediction if the square is off the map)
  double score = -1.0;   // peak normalised cross-correlation
};

// The practitioner's baseline: OpenCV matchTemplate (TM_CCOEFF_NORMED) of the
// frame window in the map square of side `search_side` around the predicted
// top-left; accepted when the peak reaches `min_score`.
NccResult ncc_search(const cv::Mat& map_grey, const cv::Mat& window, cv::Point2d predicted_top_left,
                     int search_side, double min_score);

}  // namespace hopnav
