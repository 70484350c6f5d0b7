#pragma once
#include <algorithm>
#include <cmath>

#include "hopnav/geo/map.hpp"

namespace hopnav {

// Great-circle distance (m) between two WGS-84 points on the mean-radius
// sphere (haversine): within 0.5 % of the ellipsoid everywhere, far better
// than that over the few kilometres compared here.
inline double distance_m(const LatLon& a, const LatLon& b) {
  constexpr double kMeanEarthRadius = 6371008.8;
  constexpr double kToRad = M_PI / 180.0;
  const double dlat = (b.lat - a.lat) * kToRad, dlon = (b.lon - a.lon) * kToRad;
  const double h = std::sin(dlat / 2) * std::sin(dlat / 2) +
                   std::cos(a.lat * kToRad) * std::cos(b.lat * kToRad) * std::sin(dlon / 2) * std::sin(dlon / 2);
  return 2.0 * kMeanEarthRadius * std::asin(std::min(1.0, std::sqrt(h)));
}

}  // namespace hopnav
