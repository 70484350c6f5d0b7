#pragma once
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <chrono>

#include "hopnav/localizer/localizer.hpp"
#include "hopnav/pipeline/handoff_queue.hpp"
#include "hopnav/pipeline/input_queue.hpp"
#include "hopnav/pipeline/pipeline_options.hpp"

namespace hopnav {

struct PipelineCounters {
  std::uint64_t images_received = 0, attitude_received = 0, altitude_received = 0;
  std::uint64_t images_dropped_queue = 0, sensors_dropped_queue = 0;
  std::uint64_t images_localised = 0;
};

// One localised frame, as the pipeline hands it on.
struct PipelineOutput {
  Estimate estimate;
  AttitudeInput attitude;     // the newest attitude at or after the frame (for an output's orientation)
  bool has_attitude = false;
  double latency_ms = 0.0;    // from the image's arrival to this output
  PipelineCounters counters;  // so far
  std::map<std::string, int> rejected;  // the localiser's counts by reason, so far
};

// Queue -> association -> localiser, in one of two modes:
// - threaded: start() runs the localiser on its own thread (two with
//   motion_thread: motion of a frame on one, registration of the frame
//   before it on the other); push() from any thread (DDS callbacks); stop()
//   lets it finish what is queued and joins.
// - deterministic: push() then drain()/flush() on the caller's thread, for
//   tests and replay; the same inputs give the same outputs.
// Sensors go to the localiser as they come; an image is held until attitude
// and altitude at or after its time have arrived (so interpolation brackets
// it), or until max_held_images newer images wait (threaded mode: or
// max_hold_s passed). The sink runs on the localising thread.
class LocalizerPipeline {
 public:
  using Sink = std::function<void(const PipelineOutput&)>;

  LocalizerPipeline(Localizer& localizer, const PipelineOptions& options, Sink sink);
  ~LocalizerPipeline();
  LocalizerPipeline(const LocalizerPipeline&) = delete;
  LocalizerPipeline& operator=(const LocalizerPipeline&) = delete;

  void push(PipelineInput input);

  void drain();  // deterministic: every queued input; images still waiting for sensors stay held
  void flush();  // deterministic: drain, then localise the held images too

  void start();
  void stop();

  PipelineCounters counters() const;

 private:
  void process(PipelineInput input);
  void release_ready(bool all);
  void release_stale();
  // A frame's motion stage done, waiting for registration.
  struct Moved {
    FrameMotion motion;
    std::chrono::steady_clock::time_point arrived;
    AttitudeInput attitude;
    bool has_attitude = false;
  };

  void localise(ImageInput image);
  void finish(Moved moved);  // registration and the sink
  void run();
  void run_registration();

  Localizer& localizer_;
  PipelineOptions options_;
  Sink sink_;
  InputQueue queue_;
  std::deque<ImageInput> held_;
  std::int64_t newest_attitude_ns_ = INT64_MIN, newest_altitude_ns_ = INT64_MIN;
  AttitudeInput newest_attitude_;

  std::atomic<std::uint64_t> images_received_{0}, attitude_received_{0}, altitude_received_{0};
  std::atomic<std::uint64_t> images_localised_{0};
  std::atomic<bool> running_{false};
  HandoffQueue<Moved> moved_;
  std::thread worker_;
  std::thread registration_;  // only with motion_thread, in threaded mode
};

}  // namespace hopnav
