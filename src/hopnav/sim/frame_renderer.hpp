#pragma once
#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "hopnav/frame/camera_model.hpp"
#include "hopnav/geo/map.hpp"
#include "hopnav/geo/terrain.hpp"

namespace hopnav {

// What makes a camera other than an ideal pinhole over flat ground.
struct RenderEffects {
  std::vector<double> distortion;  // Brown k1 k2 p1 p2 [k3] of the lens, empty: none
  double line_delay_s = 0.0;       // rolling shutter: row r is exposed (r - middle row) * delay after the stamp
  // Ground heights above the zero the poses' altitudes are measured from;
  // null: flat ground at 0.
  const Terrain* terrain = nullptr;

  bool ideal() const { return distortion.empty() && line_delay_s == 0.0 && terrain == nullptr; }
};

// The camera's pose `dt_s` seconds after the frame's time.
using PoseAt = std::function<CameraPose(double dt_s)>;

// Renders the perspective view of the world imagery (at its full resolution).
// Where the world is finer than the frame, the view is taken from a
// Gaussian-pyramid level of about the frame's ground resolution, so that each
// frame pixel averages the world pixels it covers instead of aliasing them.
// Frames are BGR when the world has colour, else grey.
class FrameRenderer {
 public:
  explicit FrameRenderer(const Map& world);

  // An ideal pinhole over flat ground: one homography.
  cv::Mat render(const CameraOptions& camera, const CameraPose& pose);
  // Every frame pixel's ray, through the lens distortion, from the pose of
  // its row's exposure, cast onto the terrain (occlusion by the terrain itself
  // is not modelled: the first crossing along the ray is assumed visible).
  cv::Mat render(const CameraOptions& camera, const PoseAt& pose_at, const RenderEffects& effects);

  // How far (frame pixels) the ground seen at the principal point moves in
  // the image over `exposure_s` centred on the frame's time: the motion blur.
  static cv::Point2d image_motion(const CameraOptions& camera, const PoseAt& pose_at, double exposure_s,
                                  const Terrain* terrain);

 private:
  const cv::Mat& level(int index);
  const cv::Mat& undistorted_rays(const CameraOptions& camera, const std::vector<double>& distortion);

  const Map& world_;
  std::vector<cv::Mat> pyramid_;  // level 0 = the world's own grey image
  cv::Mat rays_;                  // CV_32FC2 normalised (x, y) of every pixel's ray
  std::vector<double> rays_distortion_;
  cv::Size rays_size_;
};

}  // namespace hopnav
