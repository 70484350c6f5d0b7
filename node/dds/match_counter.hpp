#pragma once
#include <chrono>
#include <condition_variable>
#include <mutex>

namespace hopnav::dds {

// How many remote endpoints are matched right now, and a wait for a count:
// tests and tools wait for matching instead of sleeping.
class MatchCounter {
 public:
  void set(int current) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      current_ = current;
    }
    changed_.notify_all();
  }
  int current() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return current_;
  }
  bool wait_for(int at_least, std::chrono::milliseconds timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return current_ >= at_least; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int current_ = 0;
};

}  // namespace hopnav::dds
