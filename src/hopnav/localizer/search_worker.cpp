#include "hopnav/localizer/search_worker.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <chrono>
#include <cmath>


namespace hopnav {
namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
}  // namespace

SearchWorker::SearchWorker(std::unique_ptr<GlobalSearcher> searcher, const SearchWorkerOptions& options)
    : searcher_(std::move(searcher)), options_(options) {}

SearchWorker::~SearchWorker() { stop_thread(); }

void SearchWorker::start_thread() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (thread_.joinable()) return;
  stopping_ = false;
  thread_ = std::thread([this] { run(); });
}

void SearchWorker::stop_thread() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!thread_.joinable()) return;
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
  const std::lock_guard<std::mutex> lock(mutex_);
  // A request the thread had not taken is searched in collect().
  started_ = 0;
}

void SearchWorker::run() {
  // Linux: a thread's niceness is its own (setpriority on its thread id).
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), options_.nice);
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] { return stopping_ || (pending_ && !result_ && started_ != pending_->id); });
    if (stopping_) return;
    const GlobalSearchRequest request = *pending_;  // its images are shared, never written
    started_ = request.id;
    lock.unlock();
    GlobalSearchResult result = searcher_->search(request);
    lock.lock();
    if (pending_ && pending_->id == result.id) result_ = std::move(result);
    changed_.notify_all();
  }
}

void SearchWorker::submit(GlobalSearchRequest request) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    result_.reset();
    pending_ = std::move(request);
  }
  changed_.notify_all();
}

void SearchWorker::cancel() {
  const std::lock_guard<std::mutex> lock(mutex_);
  pending_.reset();
  result_.reset();
}

bool SearchWorker::pending() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return pending_.has_value();
}

std::optional<SearchWorker::Collected> SearchWorker::collect(std::int64_t t_ns) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!pending_) return std::nullopt;
  const auto due = pending_->t_ns + static_cast<std::int64_t>(std::llround(options_.apply_after_s * 1e9));
  if (t_ns <= pending_->t_ns || t_ns < due) return std::nullopt;
  const auto start = Clock::now();
  Collected out;
  if (thread_.joinable() && !stopping_) {
    out.late = !result_;
    changed_.wait(lock, [&] { return result_.has_value() || stopping_; });
  }
  if (!result_) {
    // Deterministic mode, or the thread stopped before it took the request.
    const GlobalSearchRequest request = *pending_;
    lock.unlock();
    GlobalSearchResult result = searcher_->search(request);
    lock.lock();
    result_ = std::move(result);
  }
  out.result = std::move(*result_);  // the thread keeps only the pending request's
  out.waited_ms = ms_since(start);
  pending_.reset();
  result_.reset();
  return out;
}

}  // namespace hopnav
