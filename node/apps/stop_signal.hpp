#pragma once
#include <atomic>
#include <csignal>

namespace hopnav::cli {

// SIGINT/SIGTERM set a flag that the program's loop polls (the handler does
// nothing else: only lock-free atomics are safe in a signal handler).
inline std::atomic<bool>& stop_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}

inline void install_stop_signals() {
  static_assert(std::atomic<bool>::is_always_lock_free);
  struct sigaction action {};
  action.sa_handler = [](int) { stop_requested().store(true); };
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

}  // namespace hopnav::cli
