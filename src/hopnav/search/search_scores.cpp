#include "hopnav/search/search_scores.hpp"

#include <cmath>

#include "hopnav/core/error.hpp"

namespace hopnav {

SearchScores score_particles(const std::vector<Particle>& particles, double sigma,
                             double psr_exclusion_px) {
  if (particles.empty()) throw Error("search: no particles to score");
  SearchScores s;
  for (size_t i = 0; i < particles.size(); ++i) {
    if (particles[i].distance < particles[s.best].distance) s.best = i;
  }
  s.md = particles[s.best].distance;

  const double two_sigma2 = 2.0 * sigma * sigma;
  const double md2 = s.md * s.md;
  double wsum = 0.0, wx = 0.0, wy = 0.0;
  for (const auto& p : particles) {
    const double w = std::exp(-(p.distance * p.distance - md2) / two_sigma2);
    wsum += w;
    wx += w * p.position.x;
    wy += w * p.position.y;
  }
  s.weighted_mean = {wx / wsum, wy / wsum};  // wsum >= 1: the best particle weighs 1

  const cv::Point peak = particles[s.best].position;
  double sum = 0.0, sum2 = 0.0;
  size_t n = 0;
  for (const auto& p : particles) {
    const double dx = p.position.x - peak.x, dy = p.position.y - peak.y;
    if (std::hypot(dx, dy) <= psr_exclusion_px) continue;
    sum += p.distance;
    sum2 += p.distance * p.distance;
    ++n;
  }
  if (n >= 2) {
    const double mean = sum / static_cast<double>(n);
    const double var = std::max(0.0, sum2 / static_cast<double>(n) - mean * mean);
    if (var > 0.0) s.psr = (mean - s.md) / std::sqrt(var);
  }
  return s;
}

}  // namespace hopnav
