#include "hopnav/pipeline/pipeline_options.hpp"

#include "hopnav/config/json_reader.hpp"

namespace hopnav {
namespace {
constexpr int kMaxBound = 1000000;
}

void PipelineOptions::read(JsonReader& in) {
  max_queued_images = in.integer("max_queued_images", max_queued_images, 1, kMaxBound, "frames waiting for the localiser; beyond it the oldest is dropped and counted");
  max_queued_sensor_samples = in.integer("max_queued_sensor_samples", max_queued_sensor_samples, 1, kMaxBound, "attitude and altitude samples waiting; beyond it the oldest are dropped and counted");
  max_held_images = in.integer("max_held_images", max_held_images, 1, kMaxBound, "a frame waits for the sensors of its time until this many newer frames wait");
  max_hold_s = in.number("max_hold_s", max_hold_s, 0.0, 3600.0, "... or this long (threaded mode)");
  motion_thread = in.boolean("motion_thread", motion_thread, "rectification and flow of a frame on a second thread while the one before is registered");
}

nlohmann::json PipelineOptions::to_json() const {
  return {{"max_queued_images", max_queued_images},
          {"max_queued_sensor_samples", max_queued_sensor_samples},
          {"max_held_images", max_held_images},
          {"max_hold_s", max_hold_s},
          {"motion_thread", motion_thread}};
}

}  // namespace hopnav
