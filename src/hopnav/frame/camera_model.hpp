#pragma once
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "hopnav/geo/map.hpp"

namespace hopnav {
class JsonReader;

// Pinhole camera looking down from the UAV (image top = nose).
struct CameraOptions {
  int width = 640;
  int height = 480;
  // The paper's Chameleon calibration (1280 x 960) scaled to 640 x 480.
  double fx = 464.528, fy = 464.039, cx = 311.025, cy = 217.922;
  double rate_hz = 5.0;
  // Brown model k1 k2 p1 p2 [k3] (OpenCV's order); empty: an ideal pinhole.
  // Frames are undistorted with it as they are rectified.
  std::vector<double> distortion;

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};


// Where the camera is: map-local metres (east, north), height above the flat
// ground, and the body attitude (body forward-right-down into local NED).
struct CameraPose {
  cv::Point2d east_north;
  double altitude = 0.0;
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
};

// The camera is fixed to the body looking straight down, image top towards
// the nose: camera x = body right, camera y = body backward, camera z = body down.
Eigen::Matrix3d body_from_camera();

// Homography from frame pixels (u, v, 1) to ground (east, north, 1) metres,
// for a pinhole camera over flat ground.
Eigen::Matrix3d ground_from_frame(const CameraOptions& camera, const CameraPose& pose);

// Homography from ground (east, north, 1) metres to pixels of a map grid.
Eigen::Matrix3d grid_from_ground(const MapGrid& grid);

// A homography as OpenCV's warp functions take it.
cv::Matx33d to_matx(const Eigen::Matrix3d& h);

// Half the larger side of a level frame's ground footprint per metre of
// height: a box of this half-size times the height holds what it sees.
double footprint_half_per_m(const CameraOptions& camera);

// The ground point seen at a frame pixel; empty when the ray misses the ground.
std::optional<cv::Point2d> ground_point(const CameraOptions& camera, const CameraPose& pose, cv::Point2d pixel);

// The ground points under the four frame corners (empty if one misses).
std::optional<std::vector<cv::Point2d>> footprint(const CameraOptions& camera, const CameraPose& pose);

// Pixels of a frame taken through `distortion` (Brown k1 k2 p1 p2 [k3]; empty:
// none) as the ideal pinhole's normalised coordinates ((u - cx) / fx, ...):
// the Brown model inverted iteratively, to well below a pixel for real lenses.
std::vector<cv::Point2f> undistorted_normalised(const std::vector<cv::Point2f>& pixels, const CameraOptions& camera,
                                                const std::vector<double>& distortion);

}  // namespace hopnav
