#pragma once
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "hopnav/localizer/global_searcher.hpp"
#include "hopnav/localizer/search_worker_options.hpp"

namespace hopnav {

// One global search at a time, in one of two modes:
// - deterministic (the default): the search runs on the caller's thread in
//   collect(), at the frame due to apply it;
// - threaded (start_thread): it runs on the worker's thread from submit() on,
//   and collect() at the due frame waits only if it has not finished.
// The search is a pure function of its request, so both give the same result
// at the same frame.
class SearchWorker {
 public:
  SearchWorker(std::unique_ptr<GlobalSearcher> searcher, const SearchWorkerOptions& options);
  ~SearchWorker();
  SearchWorker(const SearchWorker&) = delete;
  SearchWorker& operator=(const SearchWorker&) = delete;

  void start_thread();
  void stop_thread();  // lets the running search finish; a pending one then runs in collect()

  // The inline schedule's: the search on the caller's thread, now (no thread
  // running; nothing pending).
  GlobalSearchResult search_now(const GlobalSearchRequest& request) { return searcher_->search(request); }

  // Replaces the pending request, if any (its result, when it comes, is dropped).
  void submit(GlobalSearchRequest request);
  void cancel();
  bool pending() const;
  // A search's result as the frame due to apply it gets it.
  struct Collected {
    GlobalSearchResult result;
    double waited_ms = 0.0;  // this frame waited for the search (threaded) or ran it (deterministic)
    bool late = false;       // threaded: the search had not finished by its frame
  };
  // The pending request's result when the frame at t_ns is due to apply it
  // (searched frame + apply_after_s, and never the searched frame itself).
  std::optional<Collected> collect(std::int64_t t_ns);

 private:
  void run();

  std::unique_ptr<GlobalSearcher> searcher_;
  const SearchWorkerOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<GlobalSearchRequest> pending_;
  std::optional<GlobalSearchResult> result_;  // of pending_, once found
  std::uint64_t started_ = 0;  // id of the request the thread took last
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace hopnav
