#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace hopnav {

// One evaluated particle: window top-left on the map and its HOG distance.
struct Particle {
  cv::Point position;
  double distance = 1.0;
};

struct SearchScores {
  size_t best = 0;             // index of the particle with the minimum distance
  double md = 1.0;             // minimum distance (MD)
  cv::Point2d weighted_mean;   // E(l) = sum w_i l_i with the paper's Gaussian weights
  double psr = 0.0;            // peak-to-sidelobe ratio, see score_particles
};

// MD, the paper's Gaussian-weighted mean and PSR of one search.
//
// Weights w_i ~ exp(-d_i^2 / (2 sigma^2)) are evaluated relative to the best
// particle (the common 1/sqrt(2 pi sigma^2) and exp(-md^2/2sigma^2) factors
// cancel in the normalisation), so sigma = 0.01 does not underflow to 0/0.
//
// PSR: mu and s are the mean and standard deviation of d over the particles
// farther than `psr_exclusion_px` from the minimum; we report (mu - md) / s,
// the paper's (md - mu)/s with the sign turned so that, as for correlation
// PSR, a larger value is a more distinct match. 0 when fewer than 2 particles
// lie outside the exclusion zone or they all have the same distance.
SearchScores score_particles(const std::vector<Particle>& particles, double sigma,
                             double psr_exclusion_px);

}  // namespace hopnav
