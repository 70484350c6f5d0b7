#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <optional>

namespace hopnav {

struct AttitudeReading {
  std::int64_t t_ns = 0;
  Eigen::Quaterniond attitude;  // body FRD into local NED
  Eigen::Vector3d body_rates;   // rad/s
};

// Time-ordered sensor readings, bounded in count, interpolated at any time
// between two of them (never extrapolated beyond `max_gap_ns` of a reading).
class AttitudeBuffer {
 public:
  explicit AttitudeBuffer(size_t capacity) : capacity_(capacity) {}
  bool push(const AttitudeReading& r);  // false: out of order (dropped)
  std::optional<AttitudeReading> at(std::int64_t t_ns, std::int64_t max_gap_ns) const;

 private:
  size_t capacity_;
  std::deque<AttitudeReading> readings_;
};

class ScalarBuffer {
 public:
  explicit ScalarBuffer(size_t capacity) : capacity_(capacity) {}
  bool push(std::int64_t t_ns, double value);
  std::optional<double> at(std::int64_t t_ns, std::int64_t max_gap_ns) const;

 private:
  size_t capacity_;
  std::deque<std::pair<std::int64_t, double>> readings_;
};

}  // namespace hopnav
