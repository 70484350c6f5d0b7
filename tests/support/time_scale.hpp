#pragma once
// How much slower than normal the tests' programs run. Real-time tests (a
// replay at N frames/s into a node, a wait for a match or a fix) are sized for
// a normal build; under a sanitizer every process runs 3-15x slower, and a
// test that passes the node's frames at 20/s then measures the slowdown, not
// the node. scripts/sanitize.sh sets HOPNAV_TEST_TIME_SCALE (3 for ASan, 10
// for TSan): waits grow by it and replays slow down by it, so the same
// assertions hold. Unset, empty or out of [1, 100]: 1 (a bad value never makes
// a test stricter).
#include <chrono>
#include <cstdlib>
#include <string>

namespace hopnav::test {

inline constexpr double kMaxTimeScale = 100.0;

// The scale a value of HOPNAV_TEST_TIME_SCALE means (null: unset).
inline double parse_time_scale(const char* text) {
  if (text == nullptr || *text == '\0') return 1.0;
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (*end != '\0' || !(value >= 1.0 && value <= kMaxTimeScale)) return 1.0;
  return value;
}

inline double time_scale() {
  static const double scale = parse_time_scale(std::getenv("HOPNAV_TEST_TIME_SCALE"));
  return scale;
}

// A wait of `d` stretched by the time scale.
template <typename Rep, typename Period>
std::chrono::milliseconds scaled(std::chrono::duration<Rep, Period> d) {
  const auto ms = std::chrono::duration_cast<std::chrono::duration<double, std::milli>>(d).count();
  return std::chrono::milliseconds(static_cast<std::chrono::milliseconds::rep>(ms * time_scale()));
}

// A replay rate (a program's --rate: frames/s, or times real time) slowed by
// the time scale, as a command-line argument.
inline std::string scaled_rate(double rate) { return std::to_string(rate / time_scale()); }

// A timeout in seconds for another program's command line, stretched.
inline std::string scaled_seconds(double seconds) { return std::to_string(seconds * time_scale()); }

}  // namespace hopnav::test
