#pragma once
// Frames made up for the rectifier's tests.
#include <opencv2/core.hpp>

namespace hopnav::test {

// A 640 x 480 raw frame of random grey levels with no zero pixel, so a warped
// image is 0 exactly where the frame does not reach.
inline cv::Mat textured_frame() {
  cv::Mat raw(480, 640, CV_8U);
  cv::randu(raw, 1, 256);
  return raw;
}

}  // namespace hopnav::test
