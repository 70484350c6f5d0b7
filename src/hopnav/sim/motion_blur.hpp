#pragma once
#include <opencv2/core.hpp>

namespace hopnav {

// Smears `frame` along the image motion `motion_px` (pixels the scene moves
// during the exposure) with a line kernel: the blur of a short exposure whose
// motion is about uniform over the frame. Below half a pixel it is a copy.
cv::Mat motion_blur(const cv::Mat& frame, cv::Point2d motion_px);

}  // namespace hopnav
