#include "hopnav/localizer/sensor_buffer.hpp"

#include <algorithm>

namespace hopnav {
namespace {
// Index of the first reading at or after t, in a time-ordered deque.
template <typename Deque, typename TimeOf>
size_t lower(const Deque& d, std::int64_t t, TimeOf time_of) {
  return static_cast<size_t>(std::lower_bound(d.begin(), d.end(), t,
                                              [&](const auto& r, std::int64_t v) { return time_of(r) < v; }) -
                             d.begin());
}
}  // namespace

bool AttitudeBuffer::push(const AttitudeReading& r) {
  if (!readings_.empty() && r.t_ns <= readings_.back().t_ns) return false;
  readings_.push_back(r);
  while (readings_.size() > capacity_) readings_.pop_front();
  return true;
}

std::optional<AttitudeReading> AttitudeBuffer::at(std::int64_t t, std::int64_t max_gap_ns) const {
  auto time_of = [](const AttitudeReading& r) { return r.t_ns; };
  const size_t i = lower(readings_, t, time_of);
  if (i < readings_.size() && readings_[i].t_ns == t) return readings_[i];
  if (i == 0 || i == readings_.size()) return std::nullopt;  // not bracketed: no extrapolation
  const AttitudeReading& a = readings_[i - 1];
  const AttitudeReading& b = readings_[i];
  if (b.t_ns - a.t_ns > max_gap_ns) return std::nullopt;
  const double u = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return AttitudeReading{t, a.attitude.slerp(u, b.attitude), a.body_rates * (1 - u) + b.body_rates * u};
}

bool ScalarBuffer::push(std::int64_t t_ns, double value) {
  if (!readings_.empty() && t_ns <= readings_.back().first) return false;
  readings_.emplace_back(t_ns, value);
  while (readings_.size() > capacity_) readings_.pop_front();
  return true;
}

std::optional<double> ScalarBuffer::at(std::int64_t t, std::int64_t max_gap_ns) const {
  auto time_of = [](const std::pair<std::int64_t, double>& r) { return r.first; };
  const size_t i = lower(readings_, t, time_of);
  if (i < readings_.size() && readings_[i].first == t) return readings_[i].second;
  if (i == 0 || i == readings_.size()) return std::nullopt;
  const auto& a = readings_[i - 1];
  const auto& b = readings_[i];
  if (b.first - a.first > max_gap_ns) return std::nullopt;
  const double u = static_cast<double>(t - a.first) / static_cast<double>(b.first - a.first);
  return a.second * (1 - u) + b.second * u;
}

}  // namespace hopnav
