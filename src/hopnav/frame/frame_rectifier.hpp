#pragma once
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "hopnav/frame/camera_model.hpp"

namespace hopnav {

// A frame made to look like the map: north-up, at the map's pixels per
// metre, seen straight down, and centred on the ground point below the
// camera (so the map position of its centre IS the UAV's position), or on a
// ground point offset from it.
struct RectifiedFrame {
  cv::Mat image;          // 8-bit grey, side x side
  cv::Mat covered;        // 255 where the raw frame covers the output
  // Fraction of the central `window` x `window` square that is covered.
  double coverage(int window) const;
};

// Undistorts (Brown model k1 k2 p1 p2 [k3], if `distortion` is not empty),
// compensates the full attitude (not only yaw: roll and pitch too, by the
// flat-ground homography), scales to px_per_m and crops side x side. Where
// the raw frame is finer than the map, a Gaussian-pyramid level of it is
// sampled (area averaging, not aliasing). `centre_m`: the output's centre,
// (east, north) metres from the nadir point.
RectifiedFrame rectify_frame(const cv::Mat& raw_grey, const CameraOptions& camera,
                             const Eigen::Quaterniond& attitude, double altitude_m, double px_per_m, int side,
                             const std::vector<double>& distortion = {}, cv::Point2d centre_m = {});

}  // namespace hopnav
