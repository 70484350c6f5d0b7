#pragma once
#include <vector>

#include "hopnav/features/hog_lookup.hpp"

namespace hopnav {

// A frame's HOG descriptor with the sums the distance needs, computed once.
struct FrameDescriptor {
  std::vector<float> values;
  double sum = 0.0;
  double sum_squares = 0.0;

  explicit FrameDescriptor(std::vector<float> v);
};

// The normalised HOG distance d in [0, 1] that tau_d is compared with:
//     d = 1 - max(0, r),   r = Pearson correlation of the two descriptors.
//
// Why not a Euclidean distance: every L2-Hys block is a unit vector with
// non-negative entries, so all natural-image descriptors share a large common
// component and Euclidean distances bunch together (measured on two-date LEVIR
// crops: RMS block distance 0.15 for the right place, 0.18 for a wrong one).
// Correlation removes that common part: d = 0 is the same pattern, d = 1 a
// pattern unrelated (or anti-related) to it, and tau_d = 0.75 accepts a match
// when the descriptors correlate at r >= 0.25. The figures for right and
// wrong places are in the README ("MD and PSR").
double hog_distance(const FrameDescriptor& a, const FrameDescriptor& b);

// d between a frame and the map window with top-left (x, y), straight from
// the lookup table (no descriptor is assembled).
double hog_distance_at(const HogLookupTable& table, int x, int y, const FrameDescriptor& frame);

}  // namespace hopnav
