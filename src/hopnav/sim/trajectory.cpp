#include "hopnav/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
// The log's altitude below which the UAV counts as on the ground (NOTES.md).
constexpr double kAirborneDownM = -5.0;
// Lawnmower poses are generated at this rate and interpolated from there.
constexpr double kLawnmowerSampleHz = 10.0;

double catmull_rom(double p0, double p1, double p2, double p3, double u) {
  return 0.5 * ((2.0 * p1) + (-p0 + p2) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u * u +
                (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * u * u * u);
}
// Yaw without 2 pi jumps, so that interpolation never turns the long way round.
void unwrap_yaw(std::vector<PoseSample>& poses) {
  for (size_t i = 1; i < poses.size(); ++i) {
    while (poses[i].yaw - poses[i - 1].yaw > M_PI) poses[i].yaw -= 2 * M_PI;
    while (poses[i].yaw - poses[i - 1].yaw < -M_PI) poses[i].yaw += 2 * M_PI;
  }
}
}  // namespace

Eigen::Quaterniond attitude_quaternion(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

void roll_pitch_yaw(const Eigen::Quaterniond& q, double* roll, double* pitch, double* yaw) {
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  *roll = std::atan2(r(2, 1), r(2, 2));
  *pitch = -std::asin(std::clamp(r(2, 0), -1.0, 1.0));
  *yaw = std::atan2(r(1, 0), r(0, 0));
}

Trajectory::Trajectory(std::vector<PoseSample> samples) : samples_(std::move(samples)) {
  if (samples_.size() < 2) throw Error("trajectory: needs at least two poses");
  for (size_t i = 1; i < samples_.size(); ++i) {
    if (!(samples_[i].t > samples_[i - 1].t)) throw Error("trajectory: times must increase");
  }
}

size_t Trajectory::segment(double t) const {
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                             [](double v, const PoseSample& s) { return v < s.t; });
  const size_t i = it == samples_.begin() ? 0 : static_cast<size_t>(it - samples_.begin()) - 1;
  return std::min(i, samples_.size() - 2);
}

Eigen::Quaterniond Trajectory::attitude_at(double t) const {
  const size_t i = segment(t);
  const PoseSample& a = samples_[i];
  const PoseSample& b = samples_[i + 1];
  const double u = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
  return attitude_quaternion(a.roll, a.pitch, a.yaw).slerp(u, attitude_quaternion(b.roll, b.pitch, b.yaw));
}

PoseSample Trajectory::at(double t) const {
  const size_t i = segment(t);
  const PoseSample& p1 = samples_[i];
  const PoseSample& p2 = samples_[i + 1];
  const PoseSample& p0 = samples_[i == 0 ? 0 : i - 1];
  const PoseSample& p3 = samples_[std::min(i + 2, samples_.size() - 1)];
  const double u = std::clamp((t - p1.t) / (p2.t - p1.t), 0.0, 1.0);
  PoseSample out;
  out.t = t;
  out.north = catmull_rom(p0.north, p1.north, p2.north, p3.north, u);
  out.east = catmull_rom(p0.east, p1.east, p2.east, p3.east, u);
  out.down = catmull_rom(p0.down, p1.down, p2.down, p3.down, u);
  roll_pitch_yaw(attitude_at(t), &out.roll, &out.pitch, &out.yaw);
  return out;
}

std::vector<PoseSample> load_imav_log(const TrajectoryOptions& o) {
  std::ifstream in(o.file);
  if (!in) throw Error("trajectory: cannot open log '" + o.file + "'");
  struct Row {
    PoseSample pose;
    int index;
  };
  std::vector<Row> rows;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Row r{};
    double lat = 0, lon = 0;
    if (!(fields >> r.pose.t >> r.index >> r.pose.north >> r.pose.east >> r.pose.down >> r.pose.roll >>
          r.pose.pitch >> r.pose.yaw >> lat >> lon)) {
      throw Error("trajectory: '" + o.file + "' line " + std::to_string(number) +
                  ": expected 10 numbers (t2 index N E D roll pitch yaw lat lon)");
    }
    for (double v : {r.pose.t, r.pose.north, r.pose.east, r.pose.down, r.pose.roll, r.pose.pitch, r.pose.yaw}) {
      if (!std::isfinite(v)) {
        throw Error("trajectory: '" + o.file + "' line " + std::to_string(number) + ": not a finite number");
      }
    }
    if (r.index < o.from_index || (o.to_index >= 0 && r.index > o.to_index)) continue;
    rows.push_back(r);
  }
  // The log repeats times and poses (NOTES.md): sort, keep the first of each time.
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.pose.t < b.pose.t; });
  std::vector<PoseSample> out;
  for (const auto& r : rows) {
    if (!out.empty() && r.pose.t <= out.back().t) continue;
    out.push_back(r.pose);
  }
  if (o.airborne_only) {
    auto first = std::find_if(out.begin(), out.end(), [](const PoseSample& p) { return p.down < kAirborneDownM; });
    auto last = std::find_if(out.rbegin(), out.rend(), [](const PoseSample& p) { return p.down < kAirborneDownM; });
    if (first == out.end()) throw Error("trajectory: '" + o.file + "' has no airborne part (D < -5 m)");
    out = std::vector<PoseSample>(first, last.base());
  }
  if (out.size() < 2) throw Error("trajectory: '" + o.file + "' leaves fewer than two poses in range");
  unwrap_yaw(out);
  return out;
}

std::vector<PoseSample> make_lawnmower(double width_m, double height_m, const TrajectoryOptions& o) {
  if (width_m <= 0.0 || height_m <= 0.0) throw Error("trajectory: no room for a lawnmower pattern");
  // Waypoints: lines along east, stepping north by the spacing.
  std::vector<Eigen::Vector2d> waypoints;  // (east, north)
  const int lines = std::max(1, static_cast<int>(std::floor(height_m / o.line_spacing_m)) + 1);
  const double spacing = lines > 1 ? height_m / (lines - 1) : 0.0;
  for (int i = 0; i < lines; ++i) {
    const double n = i * spacing;
    const bool eastward = i % 2 == 0;
    waypoints.emplace_back(eastward ? 0.0 : width_m, n);
    waypoints.emplace_back(eastward ? width_m : 0.0, n);
  }
  std::vector<PoseSample> out;
  const double step = o.speed_mps / kLawnmowerSampleHz;
  double t = 0.0;
  for (size_t w = 0; w + 1 < waypoints.size(); ++w) {
    const Eigen::Vector2d a = waypoints[w], b = waypoints[w + 1];
    const double length = (b - a).norm();
    const double yaw = o.yaw_follows_track ? std::atan2(b.x() - a.x(), b.y() - a.y()) : 0.0;
    for (double s = 0.0; s < length; s += step, t += 1.0 / kLawnmowerSampleHz) {
      const Eigen::Vector2d p = a + (b - a) * (s / length);
      out.push_back({t, p.y(), p.x(), -o.altitude_m, 0.0, 0.0, yaw});
    }
  }
  const Eigen::Vector2d last = waypoints.back();
  out.push_back({t, last.y(), last.x(), -o.altitude_m, 0.0, 0.0, out.back().yaw});
  unwrap_yaw(out);
  return out;
}

}  // namespace hopnav
