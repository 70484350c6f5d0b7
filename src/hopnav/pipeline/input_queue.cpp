#include "hopnav/pipeline/input_queue.hpp"

#include <algorithm>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
bool is_image(const PipelineInput& input) { return std::holds_alternative<ImageInput>(input); }
}  // namespace

InputQueue::InputQueue(size_t max_images, size_t max_sensor_samples)
    : max_images_(max_images), max_sensors_(max_sensor_samples) {
  if (max_images_ == 0 || max_sensors_ == 0) throw Error("input queue: bounds must be at least 1");
}

void InputQueue::drop_oldest(bool image) {
  const auto it = std::find_if(items_.begin(), items_.end(),
                               [image](const PipelineInput& in) { return is_image(in) == image; });
  if (it == items_.end()) return;
  items_.erase(it);
  if (image) {
    --images_;
    ++counters_.images_dropped;
  } else {
    ++counters_.sensors_dropped;
  }
}

void InputQueue::push(PipelineInput input) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return;
    const bool image = is_image(input);
    if (image && images_ >= max_images_) drop_oldest(true);
    if (!image && items_.size() - images_ >= max_sensors_) drop_oldest(false);
    images_ += image;
    items_.push_back(std::move(input));
  }
  ready_.notify_one();
}

std::optional<PipelineInput> InputQueue::pop(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  ready_.wait_for(lock, timeout, [this] { return closed_ || !items_.empty(); });
  return take_front();
}

// Never waits: a zero-timeout wait still sleeps in the kernel until the
// deadline plus the timer slack (~60 us here), which the deterministic mode,
// trying after every input, paid 16,000 times on the demo flight (1 s of 1.9).
std::optional<PipelineInput> InputQueue::try_pop() {
  std::lock_guard<std::mutex> lock(mutex_);
  return take_front();
}

std::optional<PipelineInput> InputQueue::take_front() {
  if (items_.empty()) return std::nullopt;
  PipelineInput front = std::move(items_.front());
  items_.pop_front();
  images_ -= is_image(front);
  return front;
}

void InputQueue::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

InputQueueCounters InputQueue::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

size_t InputQueue::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return items_.size();
}

}  // namespace hopnav
