#pragma once
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "hopnav/sim/scenario.hpp"

namespace hopnav {

// One pose of the flown path: NED metres relative to the path's own origin,
// attitude as in the IMAV log (radians, NED body frame, Z-Y-X: yaw clockwise
// from north, then pitch, then roll).
struct PoseSample {
  double t = 0.0;  // seconds
  double north = 0.0, east = 0.0, down = 0.0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
};

// Rotation taking body (forward-right-down) vectors into NED.
Eigen::Quaterniond attitude_quaternion(double roll, double pitch, double yaw);
void roll_pitch_yaw(const Eigen::Quaterniond& q, double* roll, double* pitch, double* yaw);

// A path sampled at strictly increasing times; positions between samples
// follow a Catmull-Rom spline (smooth velocity), attitude is slerped.
class Trajectory {
 public:
  explicit Trajectory(std::vector<PoseSample> samples);

  double start() const { return samples_.front().t; }
  double end() const { return samples_.back().t; }
  PoseSample at(double t) const;
  Eigen::Quaterniond attitude_at(double t) const;
  const std::vector<PoseSample>& samples() const { return samples_; }

 private:
  size_t segment(double t) const;
  std::vector<PoseSample> samples_;
};

// The IMAV 2014 log ("t2 index N E D roll pitch yaw lat lon"): rows sorted
// by time, repeated times dropped, the index range and (optionally) only the
// airborne part (D < -5 m) kept. Errors name the file and line.
std::vector<PoseSample> load_imav_log(const TrajectoryOptions& options);

// Back-and-forth lines filling `width` x `height` metres (east x north, from
// the origin), at constant altitude and speed.
std::vector<PoseSample> make_lawnmower(double width_m, double height_m, const TrajectoryOptions& options);

}  // namespace hopnav
