#pragma once
#include <random>
#include <vector>

#include "hopnav/sim/scenario.hpp"

namespace hopnav {

// One frame the camera delivers: when it was exposed and what its stamp says.
struct FrameTime {
  double capture_s = 0.0;  // the truth the frame is rendered at
  double stamp_s = 0.0;    // capture + the camera-IMU offset, as the node receives it
};

// Nominal times start_s + k / rate_hz up to end_s (and at most max_frames
// nominal frames when > 0), each captured with Gaussian jitter (kept in
// order and within [start_s, end_s]), a share dropped at random, every stamp
// off by the camera's time offset.
std::vector<FrameTime> frame_times(double start_s, double end_s, double rate_hz, int max_frames,
                                   const NoiseOptions& noise, std::mt19937_64& rng);

}  // namespace hopnav
