#include "hopnav/pipeline/pipeline_options.hpp"

#include "hopnav/config/json_reader.hpp"

namespace hopnav {
namespace {
constexpr int kMaxBound = 1000000;
}

void PipelineOptions::read(JsonReader& in) {
  max_queued_images = in.integer("max_queued_images", max_queued_images, 1, kMaxBound);
  max_queued_sensor_samples = in.integer("max_queued_sensor_samples", max_queued_sensor_samples, 1, kMaxBound);
  max_held_images = in.integer("max_held_images", max_held_images, 1, kMaxBound);
  max_hold_s = in.number("max_hold_s", max_hold_s, 0.0, 3600.0);
  motion_thread = in.boolean("motion_thread", motion_thread);
}

nlohmann::json PipelineOptions::to_json() const {
  return {{"max_queued_images", max_queued_images},
          {"max_queued_sensor_samples", max_queued_sensor_samples},
          {"max_held_images", max_held_images},
          {"max_hold_s", max_hold_s},
          {"motion_thread", motion_thread}};
}

}  // namespace hopnav
