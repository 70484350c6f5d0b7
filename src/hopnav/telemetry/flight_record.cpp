#include "hopnav/telemetry/flight_record.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>

#include "hopnav/core/statistics.hpp"

namespace hopnav {
namespace {
constexpr std::chrono::seconds kRateWindow(10);
constexpr size_t kLatencyWindow = 1000;

template <typename Point>
std::vector<Point> after(const std::deque<Point>& points, std::int64_t since_ns, size_t limit) {
  const auto first = std::upper_bound(points.begin(), points.end(), since_ns,
                                      [](std::int64_t t, const Point& p) { return t < p.t_ns; });
  std::vector<Point> out;
  for (auto it = first; it != points.end() && out.size() < limit; ++it) out.push_back(*it);
  return out;
}
}  // namespace

const std::vector<double>& FlightRecord::latency_buckets_s() {
  static const std::vector<double> b = {0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0};
  return b;
}

FlightRecord::FlightRecord(size_t max_points)
    : max_points_(max_points), started_(Clock::now()), buckets_(latency_buckets_s().size(), 0) {}

std::uint64_t FlightRecord::version() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return outputs_ + gps_fixes_;
}

std::uint64_t FlightRecord::frames_recorded() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return outputs_;
}

std::uint64_t FlightRecord::wait_for_frames_after(std::uint64_t seen, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  recorded_.wait_for(lock, timeout, [&] { return outputs_ > seen; });
  return outputs_;
}

TrackPoint track_point(const Estimate& e, double gps_distance_m) {
  TrackPoint p;
  p.t_ns = e.t_ns;
  p.has_position = e.has_position;
  p.position = e.position;
  p.sigma_m = e.sigma_m();
  p.state = e.accepted ? to_string(e.state) : "rejected";
  p.reason = name_of(e.reason);
  p.md = e.md;
  p.psr = e.psr;
  p.level = to_string(e.level);
  p.global_search_running = e.global_search_running;
  p.gps_distance_m = gps_distance_m;
  return p;
}

void FlightRecord::record(const PipelineOutput& out, double gps_distance_m, Clock::time_point now) {
  const Estimate& e = out.estimate;
  const TrackPoint p = track_point(e, gps_distance_m);
  std::unique_lock<std::mutex> lock(mutex_);
  // The track is kept in time order: a frame older than the last (rejected
  // as out of order) is counted but not drawn.
  if (track_.empty() || p.t_ns > track_.back().t_ns) {
    track_.push_back(p);
    while (track_.size() > max_points_) track_.pop_front();
  }
  ++outputs_;
  last_frame_at_ = now;
  recent_frames_.push_back(now);
  while (!recent_frames_.empty() && now - recent_frames_.front() > kRateWindow) recent_frames_.pop_front();
  if (e.accepted && e.state == TrackState::registered) {
    ++fixes_;
    last_fix_ = p;
    last_fix_at_ = now;
  }
  recent_latency_ms_.push_back(out.latency_ms);
  while (recent_latency_ms_.size() > kLatencyWindow) recent_latency_ms_.pop_front();
  const double seconds = out.latency_ms / 1000.0;
  latency_sum_s_ += seconds;
  for (size_t i = 0; i < buckets_.size(); ++i) buckets_[i] += seconds <= latency_buckets_s()[i];
  counters_ = out.counters;
  rejected_.clear();
  for (const auto& [reason, n] : out.rejected) rejected_[reason] = static_cast<std::uint64_t>(n);
  lock.unlock();
  recorded_.notify_all();
}

void FlightRecord::record_gps(std::int64_t t_ns, const LatLon& position) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++gps_fixes_;
  if (!gps_.empty() && t_ns <= gps_.back().t_ns) return;
  gps_.push_back({t_ns, position});
  while (gps_.size() > max_points_) gps_.pop_front();
}

void FlightRecord::record_input_drop(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++input_dropped_[reason];
}

std::map<std::string, std::uint64_t> FlightRecord::input_dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return input_dropped_;
}

std::vector<TrackPoint> FlightRecord::track(std::int64_t since_ns, size_t limit) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return after(track_, since_ns, limit);
}

std::vector<GpsPoint> FlightRecord::gps(std::int64_t since_ns, size_t limit) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return after(gps_, since_ns, limit);
}

std::optional<GpsPoint> FlightRecord::gps_near(std::int64_t t_ns, std::int64_t max_gap_ns) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto after = std::lower_bound(gps_.begin(), gps_.end(), t_ns,
                                      [](const GpsPoint& g, std::int64_t t) { return g.t_ns < t; });
  std::optional<GpsPoint> best;
  std::int64_t best_gap = max_gap_ns;
  auto consider = [&](const GpsPoint& g) {
    const std::int64_t gap = std::abs(g.t_ns - t_ns);
    if (gap <= best_gap) best = g, best_gap = gap;
  };
  if (after != gps_.begin()) consider(*std::prev(after));
  if (after != gps_.end()) consider(*after);
  return best;
}

FlightRecord::Snapshot FlightRecord::snapshot(Clock::time_point now) const {
  std::unique_lock<std::mutex> lock(mutex_);
  Snapshot s;
  if (!track_.empty()) s.last = track_.back();
  s.last_fix = last_fix_;
  auto since = [&](const std::optional<Clock::time_point>& t) -> std::optional<double> {
    if (!t) return std::nullopt;
    return std::chrono::duration<double>(now - *t).count();
  };
  s.seconds_since_frame = since(last_frame_at_);
  s.seconds_since_fix = since(last_fix_at_);
  s.uptime_s = std::chrono::duration<double>(now - started_).count();
  const auto window_start = now - kRateWindow;
  const auto in_window = std::count_if(recent_frames_.begin(), recent_frames_.end(),
                                       [&](const Clock::time_point& t) { return t >= window_start; });
  s.frames_per_s = static_cast<double>(in_window) / std::chrono::duration<double>(kRateWindow).count();
  s.counters = counters_;
  s.rejected = rejected_;
  s.input_dropped = input_dropped_;
  s.outputs = outputs_;
  s.fixes = fixes_;
  s.gps_fixes = gps_fixes_;
  s.latency_buckets = buckets_;
  s.latency_sum_s = latency_sum_s_;
  const std::vector<double> l(recent_latency_ms_.begin(), recent_latency_ms_.end());
  lock.unlock();  // the percentiles sort: not while the localiser waits to record
  if (!l.empty()) {
    s.latency_p50_ms = percentile(l, 50);
    s.latency_p90_ms = percentile(l, 90);
    s.latency_p99_ms = percentile(l, 99);
  }
  return s;
}

}  // namespace hopnav
