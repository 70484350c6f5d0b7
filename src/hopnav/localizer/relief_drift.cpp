#include "hopnav/localizer/relief_drift.hpp"

#include <algorithm>
#include <cmath>

namespace hopnav {

void ReliefDrift::add(double rise_m, double height_m) {
  if (!std::isfinite(rise_m) || !std::isfinite(height_m) || height_m <= 0.0) return;
  add_share(rise_m / height_m, 0.0);  // a height found is no measurement of the fixes' noise
}

void ReliefDrift::add_share(double share, double noise_variance) {
  if (!std::isfinite(share) || !std::isfinite(noise_variance)) return;
  sum_squared_ += share * share - noise_variance;
  ++found_;
}

double ReliefDrift::fraction() const {
  return found_ > 0 ? std::sqrt(std::max(0.0, sum_squared_ / found_)) : 0.0;
}

}  // namespace hopnav
