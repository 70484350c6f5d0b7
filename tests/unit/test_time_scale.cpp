// The real-time tests' time scale (tests/support/time_scale.hpp): what
// scripts/sanitize.sh sets must stretch waits, and nothing may shrink them.
#include <gtest/gtest.h>

#include "support/time_scale.hpp"

using hopnav::test::parse_time_scale;

TEST(TimeScale, ReadsAScaleFromOneToAHundred) {
  EXPECT_DOUBLE_EQ(parse_time_scale("3"), 3.0);
  EXPECT_DOUBLE_EQ(parse_time_scale("10"), 10.0);
  EXPECT_DOUBLE_EQ(parse_time_scale("2.5"), 2.5);
  EXPECT_DOUBLE_EQ(parse_time_scale("1"), 1.0);
  EXPECT_DOUBLE_EQ(parse_time_scale("100"), 100.0);
}

TEST(TimeScale, AnythingElseMeansNormalSpeed) {
  for (const char* text : {"", "0", "0.5", "-3", "101", "nan", "inf", "3x", "x", " "}) {
    EXPECT_DOUBLE_EQ(parse_time_scale(text), 1.0) << "'" << text << "'";
  }
  EXPECT_DOUBLE_EQ(parse_time_scale(nullptr), 1.0);
}

TEST(TimeScale, StretchesWaitsAndSlowsReplaysByTheScale) {
  // The test process's own scale (1 unless HOPNAV_TEST_TIME_SCALE is set).
  const double scale = hopnav::test::time_scale();
  using namespace std::chrono_literals;
  EXPECT_EQ(hopnav::test::scaled(30s).count(), static_cast<long>(30000 * scale));
  EXPECT_EQ(hopnav::test::scaled(0ms).count(), 0);
  // As text for a command line: to its printed precision (20 / 3 = "6.666667").
  constexpr double kPrinted = 1e-6;
  EXPECT_NEAR(std::stod(hopnav::test::scaled_rate(20)), 20 / scale, kPrinted * 20);
  EXPECT_NEAR(std::stod(hopnav::test::scaled_seconds(90)), 90 * scale, kPrinted * 90 * scale);
}
