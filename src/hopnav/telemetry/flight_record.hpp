#pragma once
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "hopnav/geo/map.hpp"
#include "hopnav/pipeline/localizer_pipeline.hpp"

namespace hopnav {

// One frame's result as an operator sees it.
struct TrackPoint {
  std::int64_t t_ns = 0;
  bool has_position = false;
  LatLon position;
  double sigma_m = 0.0;
  std::string state;   // initialising | registered | predicted | lost | rejected
  std::string reason;  // for rejected frames
  double md = 0.0, psr = 0.0;
  std::string level;
  bool global_search_running = false;  // a background global search ran beside the frame
  double gps_distance_m = 0.0;  // NaN without a GPS fix of that time
};

// The track point of one estimate (gps_distance_m: NaN without GPS).
TrackPoint track_point(const Estimate& e, double gps_distance_m);

struct GpsPoint {
  std::int64_t t_ns = 0;
  LatLon position;
};

// What the node has done so far, for status pages and metrics: the recent
// track (bounded), GPS fixes, counters, rates and latency. Thread-safe: the
// localiser thread records, HTTP threads read.
class FlightRecord {
 public:
  using Clock = std::chrono::steady_clock;

  explicit FlightRecord(size_t max_points = 100000);

  void record(const PipelineOutput& out, double gps_distance_m, Clock::time_point now = Clock::now());
  void record_gps(std::int64_t t_ns, const LatLon& position);
  void record_input_drop(const std::string& reason);

  std::map<std::string, std::uint64_t> input_dropped() const;

  // How many frames were recorded; waits up to `timeout` for it to pass `seen`
  // (live streams wake on new frames instead of polling).
  std::uint64_t frames_recorded() const;
  // Changes whenever a frame or a GPS fix is recorded: documents built from
  // the record can be reused while it stays the same.
  std::uint64_t version() const;
  std::uint64_t wait_for_frames_after(std::uint64_t seen, std::chrono::milliseconds timeout) const;

  // Points with t_ns > since_ns, oldest first, at most `limit`.
  std::vector<TrackPoint> track(std::int64_t since_ns, size_t limit) const;
  std::vector<GpsPoint> gps(std::int64_t since_ns, size_t limit) const;
  // The GPS fix nearest in time to t_ns, if one is within max_gap_ns.
  std::optional<GpsPoint> gps_near(std::int64_t t_ns, std::int64_t max_gap_ns) const;

  struct Snapshot {
    std::optional<TrackPoint> last;      // the last frame's result
    std::optional<TrackPoint> last_fix;  // the last registered frame
    std::optional<double> seconds_since_frame, seconds_since_fix;  // wall clock
    double uptime_s = 0.0;
    double frames_per_s = 0.0;  // over the last kRateWindow
    PipelineCounters counters;
    std::map<std::string, std::uint64_t> rejected;       // by the localiser
    std::map<std::string, std::uint64_t> input_dropped;  // by the node, before the localiser
    std::uint64_t outputs = 0, fixes = 0, gps_fixes = 0;
    double latency_p50_ms = 0, latency_p90_ms = 0, latency_p99_ms = 0;  // last kLatencyWindow frames
    std::vector<std::uint64_t> latency_buckets;  // cumulative counts per kLatencyBucketsS, Prometheus style
    double latency_sum_s = 0.0;
  };
  Snapshot snapshot(Clock::time_point now = Clock::now()) const;

  // Upper bounds (s) of the latency histogram buckets (+Inf is implied).
  static const std::vector<double>& latency_buckets_s();

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable recorded_;
  size_t max_points_;
  Clock::time_point started_;
  std::deque<TrackPoint> track_;
  std::deque<GpsPoint> gps_;
  std::optional<TrackPoint> last_fix_;
  std::optional<Clock::time_point> last_frame_at_, last_fix_at_;
  std::deque<Clock::time_point> recent_frames_;
  std::deque<double> recent_latency_ms_;
  std::vector<std::uint64_t> buckets_;
  double latency_sum_s_ = 0.0;
  PipelineCounters counters_;
  std::map<std::string, std::uint64_t> rejected_, input_dropped_;
  std::uint64_t outputs_ = 0, fixes_ = 0, gps_fixes_ = 0;
};

}  // namespace hopnav
