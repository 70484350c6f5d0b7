#pragma once
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "hopnav/core/thread_niceness.hpp"
#include "hopnav/core/units.hpp"
#include "hopnav/localizer/search_worker_options.hpp"

namespace hopnav {

// One search at a time beside the tracking, in one of two modes:
// - deterministic (the default): the search runs on the caller's thread in
//   collect(), at the frame due to apply it;
// - threaded (start_thread): it runs on the worker's thread from submit() on,
//   and collect() at the due frame waits only if it has not finished.
// Searcher::search is a pure function of its request (Searcher::Request, with
// an id and the searched frame's t_ns; Searcher::Result, with the id), so both
// modes give the same result at the same frame. The global searches
// (SearchWorker) and the height searches (HeightWorker) are its two uses.
template <typename Searcher>
class BackgroundWorker {
 public:
  using Request = typename Searcher::Request;
  using Result = typename Searcher::Result;

  BackgroundWorker(std::unique_ptr<Searcher> searcher, const SearchWorkerOptions& options)
      : searcher_(std::move(searcher)), options_(options) {}
  ~BackgroundWorker() { stop_thread(); }
  BackgroundWorker(const BackgroundWorker&) = delete;
  BackgroundWorker& operator=(const BackgroundWorker&) = delete;

  void start_thread() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (thread_.joinable()) return;
    stopping_ = false;
    thread_ = std::thread([this] { run(); });
  }
  // Lets the running search finish; a pending one then runs in collect().
  void stop_thread() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!thread_.joinable()) return;
      stopping_ = true;
    }
    changed_.notify_all();
    thread_.join();
    const std::lock_guard<std::mutex> lock(mutex_);
    started_ = 0;  // a request the thread had not taken is searched in collect()
  }

  // Called on the worker's thread with each result as its search ends (the
  // threaded mode only: what it does must not change any result, e.g. warm a
  // cache the result's frame will read). Set before start_thread.
  void on_found(std::function<void(const Result&)> hook) { on_found_ = std::move(hook); }

  // The inline schedule's: the search on the caller's thread, now (no thread
  // running; nothing pending).
  Result search_now(const Request& request) { return searcher_->search(request); }

  // Replaces the pending request, if any (its result, when it comes, is dropped).
  void submit(Request request) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      result_.reset();
      pending_ = std::move(request);
    }
    changed_.notify_all();
  }
  void cancel() {
    const std::lock_guard<std::mutex> lock(mutex_);
    pending_.reset();
    result_.reset();
  }
  bool pending() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return pending_.has_value();
  }

  // A search's result as the frame due to apply it gets it.
  struct Collected {
    Result result;
    double waited_ms = 0.0;  // this frame waited for the search (threaded) or ran it (deterministic)
    bool late = false;       // threaded: the search had not finished by its frame
  };
  // The pending request's result when the frame at t_ns is due to apply it
  // (searched frame + apply_after_s, and never the searched frame itself).
  std::optional<Collected> collect(std::int64_t t_ns) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!pending_) return std::nullopt;
    const auto due = pending_->t_ns + to_ns(options_.apply_after_s);
    if (t_ns <= pending_->t_ns || t_ns < due) return std::nullopt;
    const auto start = std::chrono::steady_clock::now();
    Collected out;
    if (thread_.joinable() && !stopping_) {
      out.late = !result_;
      changed_.wait(lock, [&] { return result_.has_value() || stopping_; });
    }
    if (!result_) {
      // Deterministic mode, or the thread stopped before it took the request.
      const Request request = *pending_;
      lock.unlock();
      Result result = searcher_->search(request);
      lock.lock();
      result_ = std::move(result);
    }
    out.result = std::move(*result_);  // the thread keeps only the pending request's
    out.waited_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    pending_.reset();
    result_.reset();
    return out;
  }

 private:
  void run() {
    set_this_thread_niceness(options_.nice);
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      changed_.wait(lock, [&] { return stopping_ || (pending_ && !result_ && started_ != pending_->id); });
      if (stopping_) return;
      const Request request = *pending_;  // its images are shared, never written
      started_ = request.id;
      lock.unlock();
      Result result = searcher_->search(request);
      if (on_found_) on_found_(result);
      lock.lock();
      if (pending_ && pending_->id == result.id) result_ = std::move(result);
      changed_.notify_all();
    }
  }

  std::unique_ptr<Searcher> searcher_;
  const SearchWorkerOptions options_;
  std::function<void(const Result&)> on_found_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<Request> pending_;
  std::optional<Result> result_;  // of pending_, once found
  std::uint64_t started_ = 0;     // id of the request the thread took last
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace hopnav
