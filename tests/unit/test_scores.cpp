#include <gtest/gtest.h>

#include <cmath>

#include "hopnav/core/error.hpp"
#include "hopnav/search/search_scores.hpp"

using hopnav::Particle;

namespace {
std::vector<Particle> grid_with_minimum_at(cv::Point minimum, double depth) {
  std::vector<Particle> ps;
  for (int y = -20; y <= 20; y += 4) {
    for (int x = -20; x <= 20; x += 4) {
      const double r = std::hypot(x - minimum.x, y - minimum.y);
      ps.push_back({{x, y}, 0.9 - depth * std::exp(-r * r / 50.0) + 0.001 * ((x * 7 + y * 13) % 5)});
    }
  }
  return ps;
}
}  // namespace

TEST(Scores, PaperSigmaDoesNotUnderflow) {
  // With sigma = 0.01 every raw weight exp(-d^2 / 2 sigma^2) is 0 in double
  // precision for d >= 0.4; the estimate must still be the best particle.
  const auto ps = grid_with_minimum_at({8, -4}, 0.4);
  const hopnav::SearchScores s = hopnav::score_particles(ps, 0.01, 5.0);
  ASSERT_TRUE(std::isfinite(s.weighted_mean.x));
  EXPECT_EQ(ps[s.best].position, cv::Point(8, -4));
  EXPECT_NEAR(s.weighted_mean.x, 8.0, 1e-9);
  EXPECT_NEAR(s.weighted_mean.y, -4.0, 1e-9);
  EXPECT_NEAR(s.md, ps[s.best].distance, 0.0);
}

TEST(Scores, WideSigmaAveragesThePositions) {
  const std::vector<Particle> ps = {{{0, 0}, 0.5}, {{10, 0}, 0.5}, {{0, 10}, 0.5}, {{10, 10}, 0.5}};
  const hopnav::SearchScores s = hopnav::score_particles(ps, 0.01, 5.0);
  EXPECT_NEAR(s.weighted_mean.x, 5.0, 1e-9);
  EXPECT_NEAR(s.weighted_mean.y, 5.0, 1e-9);
  // Two particles near the minimum, pulled together by a wide Gaussian.
  const std::vector<Particle> pair = {{{0, 0}, 0.30}, {{4, 0}, 0.31}, {{40, 0}, 0.9}};
  const hopnav::SearchScores wide = hopnav::score_particles(pair, 1.0, 5.0);
  EXPECT_GT(wide.weighted_mean.x, 1.0);
  EXPECT_LT(wide.weighted_mean.x, 20.0);
}

TEST(Scores, PsrIsLargerForADistinctMinimum) {
  const auto sharp = hopnav::score_particles(grid_with_minimum_at({0, 0}, 0.6), 0.01, 5.0);
  const auto weak = hopnav::score_particles(grid_with_minimum_at({0, 0}, 0.05), 0.01, 5.0);
  EXPECT_GT(sharp.psr, weak.psr);
  EXPECT_GT(sharp.psr, 3.0);
}

TEST(Scores, PsrExcludesTheNeighbourhoodOfTheMinimum) {
  // Sidelobe = the particles farther than 5 px: {0.8, 0.9} -> mean 0.85, sd 0.05.
  const std::vector<Particle> ps = {{{0, 0}, 0.2}, {{3, 0}, 0.25}, {{0, 4}, 0.3},
                                    {{20, 0}, 0.8}, {{0, 20}, 0.9}};
  const auto s = hopnav::score_particles(ps, 0.01, 5.0);
  EXPECT_NEAR(s.psr, (0.85 - 0.2) / 0.05, 1e-9);
  const std::vector<Particle> too_few = {{{0, 0}, 0.2}, {{20, 0}, 0.8}};
  EXPECT_EQ(hopnav::score_particles(too_few, 0.01, 5.0).psr, 0.0);
  EXPECT_THROW(hopnav::score_particles({}, 0.01, 5.0), hopnav::Error);
}
