#include "hopnav/sim/frame_timing.hpp"

#include <algorithm>

#include "hopnav/sim/sensors.hpp"

namespace hopnav {
namespace {
// Jitter is clipped to this share of the frame interval: a late frame never
// overtakes the next one.
constexpr double kMaxJitterShare = 0.45;
}  // namespace

std::vector<FrameTime> frame_times(double start_s, double end_s, double rate_hz, int max_frames,
                                   const NoiseOptions& noise, std::mt19937_64& rng) {
  const double interval = 1.0 / rate_hz;
  const double max_jitter = kMaxJitterShare * interval;
  std::bernoulli_distribution dropped(noise.frame_drop_rate);
  std::vector<FrameTime> out;
  for (long k = 0;; ++k) {
    const double nominal = start_s + static_cast<double>(k) * interval;
    if (nominal > end_s + 1e-9 || (max_frames > 0 && k >= max_frames)) break;
    const double jitter = std::clamp(draw(rng, noise.frame_jitter_ms * 1e-3), -max_jitter, max_jitter);
    const bool drop = noise.frame_drop_rate > 0.0 && dropped(rng);
    // The first frame is always delivered: a flight starts from a frame.
    if (drop && !out.empty()) continue;
    FrameTime f;
    f.capture_s = std::clamp(nominal + jitter, start_s, end_s);
    f.stamp_s = f.capture_s + noise.camera_time_offset_ms * 1e-3;
    out.push_back(f);
  }
  return out;
}

}  // namespace hopnav
