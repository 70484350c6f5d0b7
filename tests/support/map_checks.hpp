#pragma once
#include <cmath>

#include "hopnav/geo/map.hpp"

namespace hopnav::test {

// Whether the map has data at (the pixel nearest) p; false off the map.
inline bool valid_at(const hopnav::Map& map, cv::Point2d p) {
  const cv::Point q(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
  if (q.x < 0 || q.y < 0 || q.x >= map.width() || q.y >= map.height()) return false;
  return map.valid().at<uchar>(q) != 0;
}

}  // namespace hopnav::test
