#pragma once
#include <cstddef>
#include <vector>

#include "hopnav/features/hog_options.hpp"

namespace hopnav {

// The weights cv::HOGDescriptor gives a pixel's gradient vote within a block,
// split into one factor per axis: the block's Gaussian times OpenCV's bilinear
// share of the cell. Both the map's lookup table and the frame's window
// descriptor accumulate with these, so the two agree with OpenCV and with
// each other.
//
// axis_weights(options)[c][j]: weight of offset j (0..block-1) along one axis
// into cell c (0..cells-1) along that axis.
std::vector<std::vector<float>> hog_axis_weights(const HogOptions& options);

// cv::HOGDescriptor's normalizeBlockHistogram: L2, clip at the L2-Hys
// threshold, L2 again.
void normalise_l2hys(float* histogram, size_t size);

}  // namespace hopnav
