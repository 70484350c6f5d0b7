#pragma once
#include <cmath>
#include <cstdint>

namespace hopnav {

// Sensor time is nanoseconds; durations in the configuration are seconds.
inline std::int64_t to_ns(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1e9)); }

// Memory budgets in the configuration are MiB (the `*_mb` and `*_mib` keys alike).
inline constexpr double kBytesPerMib = 1024.0 * 1024.0;

}  // namespace hopnav
