#include "hopnav/pipeline/localizer_pipeline.hpp"

#include <chrono>

namespace hopnav {
namespace {
// How long the worker sleeps on an empty queue before looking at the stop flag.
constexpr std::chrono::milliseconds kPollInterval(50);
// Frames whose motion is done ahead of registration: one is enough to keep
// both threads busy; more would only make published positions staler.
constexpr size_t kMovedAhead = 1;
}  // namespace

LocalizerPipeline::LocalizerPipeline(Localizer& localizer, const PipelineOptions& options, Sink sink)
    : localizer_(localizer),
      options_(options),
      sink_(std::move(sink)),
      queue_(static_cast<size_t>(options.max_queued_images), static_cast<size_t>(options.max_queued_sensor_samples)),
      moved_(kMovedAhead) {}

LocalizerPipeline::~LocalizerPipeline() { stop(); }

void LocalizerPipeline::push(PipelineInput input) {
  if (std::holds_alternative<ImageInput>(input)) {
    ++images_received_;
  } else if (std::holds_alternative<AttitudeInput>(input)) {
    ++attitude_received_;
  } else {
    ++altitude_received_;
  }
  queue_.push(std::move(input));
}

void LocalizerPipeline::process(PipelineInput input) {
  if (auto* a = std::get_if<AttitudeInput>(&input)) {
    localizer_.feed_attitude(a->t_ns, a->attitude, a->body_rates);
    if (a->t_ns > newest_attitude_ns_) {
      newest_attitude_ns_ = a->t_ns;
      newest_attitude_ = *a;
    }
  } else if (auto* h = std::get_if<AltitudeInput>(&input)) {
    localizer_.feed_altitude(h->t_ns, h->altitude_m);
    if (h->t_ns > newest_altitude_ns_) newest_altitude_ns_ = h->t_ns;
  } else {
    held_.push_back(std::move(std::get<ImageInput>(input)));
  }
  release_ready(false);
}

void LocalizerPipeline::release_ready(bool all) {
  while (!held_.empty()) {
    const ImageInput& oldest = held_.front();
    const bool bracketed = newest_attitude_ns_ >= oldest.t_ns && newest_altitude_ns_ >= oldest.t_ns;
    if (!all && !bracketed && static_cast<int>(held_.size()) <= options_.max_held_images) return;
    ImageInput image = std::move(held_.front());
    held_.pop_front();
    localise(std::move(image));
  }
}

void LocalizerPipeline::release_stale() {
  const auto limit = std::chrono::duration<double>(options_.max_hold_s);
  while (!held_.empty() && std::chrono::steady_clock::now() - held_.front().arrived > limit) {
    ImageInput image = std::move(held_.front());
    held_.pop_front();
    localise(std::move(image));
  }
}

void LocalizerPipeline::localise(ImageInput image) {
  Moved moved;
  moved.motion = localizer_.motion(image.t_ns, image.grey);
  moved.arrived = image.arrived;
  moved.attitude = newest_attitude_;
  moved.has_attitude = newest_attitude_ns_ != INT64_MIN;
  if (registration_.joinable()) {
    moved_.push(std::move(moved));
  } else {
    finish(std::move(moved));
  }
}

void LocalizerPipeline::finish(Moved moved) {
  PipelineOutput out;
  out.estimate = localizer_.register_motion(moved.motion);
  out.attitude = moved.attitude;
  out.has_attitude = moved.has_attitude;
  ++images_localised_;
  out.latency_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - moved.arrived).count();
  out.counters = counters();
  out.rejected = localizer_.rejected();
  if (sink_) sink_(out);
}

void LocalizerPipeline::run_registration() {
  localizer_.warm_up();
  while (auto moved = moved_.pop()) finish(std::move(*moved));
}

void LocalizerPipeline::drain() {
  while (auto input = queue_.try_pop()) process(std::move(*input));
}

void LocalizerPipeline::flush() {
  drain();
  release_ready(true);
}

void LocalizerPipeline::run() {
  while (running_) {
    if (auto input = queue_.pop(kPollInterval)) process(std::move(*input));
    release_stale();
  }
  flush();
}

void LocalizerPipeline::start() {
  if (running_.exchange(true)) return;
  localizer_.start_search_thread();
  if (options_.motion_thread) {
    moved_.reopen();
    registration_ = std::thread([this] { run_registration(); });
  }
  worker_ = std::thread([this] { run(); });
}

void LocalizerPipeline::stop() {
  running_ = false;
  if (worker_.joinable()) worker_.join();
  // The worker has handed over its last frame: registration finishes them.
  moved_.close();
  if (registration_.joinable()) registration_.join();
  localizer_.stop_search_thread();
}

PipelineCounters LocalizerPipeline::counters() const {
  const InputQueueCounters q = queue_.counters();
  PipelineCounters c;
  c.images_received = images_received_;
  c.attitude_received = attitude_received_;
  c.altitude_received = altitude_received_;
  c.images_dropped_queue = q.images_dropped;
  c.sensors_dropped_queue = q.sensors_dropped;
  c.images_localised = images_localised_;
  return c;
}

}  // namespace hopnav
