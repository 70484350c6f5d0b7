#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace hopnav {

// What a correlation compares, computed from grey levels (float channels):
//   "grey"         grey levels;
//   "gradient"     gradient magnitude;
//   "orientation"  gradient direction as a unit vector (gx, gy)/|g|, so every
//                  edge counts alike whatever its contrast;
//   "orientation2" the same with doubled angles (cos 2t, sin 2t): also blind
//                  to contrast reversal between dates.
// A Gaussian of blur_sigma px first removes detail that changes between dates.
// Throws hopnav::Error on an unknown signal.
const std::vector<std::string>& correlation_signal_names();

std::vector<cv::Mat> correlation_channels(const cv::Mat& grey, const std::string& signal, double blur_sigma);

// The same channels merged into one multi-channel float image.
cv::Mat correlation_image(const cv::Mat& grey, const std::string& signal, double blur_sigma);

}  // namespace hopnav
