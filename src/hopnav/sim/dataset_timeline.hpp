#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "hopnav/pipeline/pipeline_inputs.hpp"
#include "hopnav/sim/dataset.hpp"

namespace hopnav {

// One record of a dataset, in the order a flight produced them.
struct TimelineEvent {
  enum class Kind { attitude, altitude, image };
  std::int64_t t_ns = 0;
  Kind kind = Kind::attitude;
  size_t index = 0;  // into d.imu, d.altitude or d.frames
};

// Every record of the dataset by time; at equal times sensors come before
// images (a frame's own-time sample is there when the frame is).
std::vector<TimelineEvent> dataset_timeline(const Dataset& d);

// Replays a dataset as pipeline inputs in timeline order, frames read as
// 8-bit grey (throws hopnav::Error naming a frame that does not load).
void replay_dataset(const Dataset& d, const std::function<void(PipelineInput)>& push);

}  // namespace hopnav
