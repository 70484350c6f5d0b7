#pragma once
#include <time.h>

namespace hopnav {

// CPU time the calling thread has used, in ms. Per-frame work measured with
// it is the method's cost on one core: other processes taking the core away
// on a shared machine do not lengthen it (they still share the caches).
inline double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  constexpr double kMsPerS = 1e3, kMsPerNs = 1e-6;
  return static_cast<double>(t.tv_sec) * kMsPerS + static_cast<double>(t.tv_nsec) * kMsPerNs;
}

}  // namespace hopnav
