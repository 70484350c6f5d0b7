#pragma once
#include <cstddef>
#include <nlohmann/json.hpp>

namespace hopnav {
class JsonReader;

// The stage between receiving input and the localiser.
struct PipelineOptions {
  // Bounded queue: the newest images win (drop oldest, counted). At 30 Hz four
  // images are 130 ms of backlog, more than a navigation output should carry.
  int max_queued_images = 4;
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

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
