#include "hopnav/localizer/relief_drift.hpp"

#include <cmath>

namespace hopnav {

void ReliefDrift::add(double rise_m, double height_m) {
  if (!std::isfinite(rise_m) || !std::isfinite(height_m) || height_m <= 0.0) return;
  const double share = rise_m / height_m;
  sum_squared_ += share * share;
  ++found_;
}

double ReliefDrift::fraction() const { return found_ > 0 ? std::sqrt(sum_squared_ / found_) : 0.0; }

}  // namespace hopnav
