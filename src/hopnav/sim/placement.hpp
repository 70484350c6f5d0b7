#pragma once
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "hopnav/geo/map.hpp"
#include "hopnav/frame/camera_model.hpp"
#include "hopnav/sim/trajectory.hpp"

namespace hopnav {

// How a path (in its own NED metres) is laid onto the map: rotated clockwise
// by a multiple of 90 degrees, translated, and possibly cut in time.
struct Placement {
  int rotation_deg = 0;
  cv::Point2d offset;  // map-local (east, north) metres of the path's origin
  double start_s = 0.0, end_s = 0.0;
  int frames_exempt = 0;  // steeply tilted frames not held to the fit (they may see past the imagery)

  cv::Point2d place(double north, double east) const;      // -> map-local (east, north)
  Eigen::Quaterniond place(const Eigen::Quaterniond& attitude) const;  // yaw turned with the path
  CameraPose camera_pose(const Trajectory& path, double t) const;
  nlohmann::json to_json() const;
};

// The placement ("fit") that keeps the footprint of every frame (times from
// the path's start at rate_hz) on pixels where `valid` (on map's grid) is set:
// the translation closest to the map's centre, trying 0/90/180/270 degrees,
// and, if the whole path fits nowhere (and allow_time_crop), the longest
// part of it that does. Frames whose camera axis is tilted more than
// kMaxFitTiltDeg from the vertical look far beyond the flight (the IMAV log
// pitches to 45 deg for a few seconds); they are not held to the fit.
// Raises hopnav::Error saying why when nothing fits.
Placement fit_placement(const Trajectory& path, const CameraOptions& camera, double rate_hz, const Map& map,
                        const cv::Mat& valid, bool allow_time_crop = true);

}  // namespace hopnav
