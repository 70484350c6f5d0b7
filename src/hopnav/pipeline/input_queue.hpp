#pragma once
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

#include "hopnav/pipeline/pipeline_inputs.hpp"

namespace hopnav {

struct InputQueueCounters {
  std::uint64_t images_dropped = 0;   // oldest images pushed out by newer ones
  std::uint64_t sensors_dropped = 0;  // oldest attitude/altitude samples pushed out
};

// The bounded queue between the threads that receive input and the thread
// that localises. Images and sensor samples are bounded separately; when full,
// the OLDEST of that kind is dropped and counted (a navigation output wants
// the newest frame, not a backlog). Arrival order is kept.
class InputQueue {
 public:
  InputQueue(size_t max_images, size_t max_sensor_samples);

  void push(PipelineInput input);
  // Waits up to `timeout` for an input; empty on timeout or after close().
  std::optional<PipelineInput> pop(std::chrono::milliseconds timeout);
  std::optional<PipelineInput> try_pop();  // never waits
  void close();  // wakes every waiting pop

  InputQueueCounters counters() const;
  size_t size() const;

 private:
  void drop_oldest(bool image);
  std::optional<PipelineInput> take_front();  // the mutex held

  size_t max_images_, max_sensors_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<PipelineInput> items_;
  size_t images_ = 0;
  bool closed_ = false;
  InputQueueCounters counters_;
};

}  // namespace hopnav
