// A flight log file as the archive reads it back (possibly cut by a crash,
// or damaged on disk): line splitting, JSON, field checks, thinning.
#include <sstream>

#include "hopnav/telemetry/flight_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  const size_t max_points = size % 7;  // 0 (all) or a few: thinning too
  const auto c = hopnav::parse_flight_log("flight-fuzz", in, max_points);
  if (max_points > 0 && c.points.size() > max_points) __builtin_trap();
  return 0;
}
