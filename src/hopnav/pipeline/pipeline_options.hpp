#pragma once
#include <cstddef>
#include <nlohmann/json.hpp>

namespace hopnav {
class JsonReader;

// The stage between receiving input and the localiser.
struct PipelineOptions {
  // Bounded queue: the newest images win (drop oldest, counted). At 30 Hz
  // eight images are 270 ms of backlog: enough to ride out a global search
  // (re-initialisation) with HTTP clients sharing the CPU — measured with
  // scripts/reliability.sh load: 4 dropped 4 (alone) and 15 (under wrk) of
  // 1,440 frames, 8 dropped none in either — and still a bound on how stale
  // a published position can get.
  int max_queued_images = 8;
  // Sensor samples queued (50 Hz IMU + 20 Hz altitude: 4000 are ~57 s).
  int max_queued_sensor_samples = 4000;
  // An image waits until attitude and altitude from its own time on have
  // arrived (images and sensors come on different topics, in any order).
  // When this many newer images are waiting too, the oldest is localised
  // anyway, and the localiser rejects it with the reason (sensors stopped).
  int max_held_images = 3;
  // ... or when it has waited this long (threaded mode only: the
  // deterministic mode never looks at the clock). The last frame of a flight
  // has no newer image to push it out.
  double max_hold_s = 1.0;
  // Threaded mode: a frame's rectification and optical flow run on a second
  // thread while the previous frame is registered (Localizer::motion and
  // register_motion, one frame apart; the same results as in turn). Pays
  // when frames come faster than one core localises them.
  bool motion_thread = true;

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
