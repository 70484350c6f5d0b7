#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "hopnav/geo/map.hpp"
#include "hopnav/frame/camera_model.hpp"

namespace hopnav {

// Renders the perspective view of the world imagery (at its full resolution)
// on flat ground. Where the world is finer than the frame, the view is taken
// from a Gaussian-pyramid level of about the frame's ground resolution, so
// that each frame pixel averages the world pixels it covers instead of
// aliasing them. Frames are BGR when the world has colour, else grey.
class FrameRenderer {
 public:
  explicit FrameRenderer(const Map& world);

  cv::Mat render(const CameraOptions& camera, const CameraPose& pose);

 private:
  const Map& world_;
  std::vector<cv::Mat> pyramid_;  // level 0 = the world's own grey image
};

}  // namespace hopnav
