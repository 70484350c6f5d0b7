#pragma once
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "hopnav/frame/camera_model.hpp"
#include "hopnav/motion/feature_tracker.hpp"

namespace hopnav {

// Inter-frame translation of the camera over flat ground from tracked points,
// both ways of the paper. Tracked pixels are undistorted by the camera's lens
// model (CameraOptions::distortion) first. Attitudes rotate body FRD vectors
// into local NED; the result is the camera's displacement (north, east, down)
// in metres.
struct TranslationInput {
  const std::vector<PointPair>* pairs = nullptr;
  CameraOptions camera;
  Eigen::Quaterniond attitude_previous, attitude_current;
  Eigen::Vector3d body_rates;  // rad/s at the middle of the interval (motion field only)
  double altitude_m = 0.0;     // above the ground at the previous frame
  double dt_s = 0.0;
};

// Homography decomposition: H = R + (1/h) t N^T between the two views
// (normalised coordinates), with R, N and h from the avionics, so
// t = h (H - R) N; H by RANSAC. Needs >= 8 inlier pairs.
std::optional<Eigen::Vector3d> translation_by_homography(const TranslationInput& in);

// Motion field (Longuet-Higgins & Prazdny 1980, normalised image coordinates,
// camera velocity V and rotation rate W in camera axes, scene static):
//   u = (-Vx + x Vz) / Z + x y Wx - (1 + x^2) Wy + y Wz
//   v = (-Vy + y Vz) / Z + (1 + y^2) Wx - x y Wy - x Wz
// The paper prints the rotational part with other signs (and f); these are
// the standard equations. W from the IMU rates, Z per point from the ground
// plane at the barometric altitude; every point gives two linear equations in
// V, solved by least squares with two rounds of 3-MAD outlier trimming.
std::optional<Eigen::Vector3d> translation_by_motion_field(const TranslationInput& in);

}  // namespace hopnav
