#include "hopnav/sim/frame_renderer.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"
#include "hopnav/frame/pyramid_sampling.hpp"

namespace hopnav {
namespace {
constexpr int kMaxLevels = 8;
}  // namespace

FrameRenderer::FrameRenderer(const Map& world) : world_(world) {
  pyramid_.push_back(world.colour().empty() ? world.grey() : world.colour());
}

cv::Mat FrameRenderer::render(const CameraOptions& camera, const CameraPose& pose) {
  const Eigen::Matrix3d frame_to_world = grid_from_ground(world_.grid()) * ground_from_frame(camera, pose);
  // World pixels per frame pixel at the principal point.
  const auto c0 = ground_point(camera, pose, {camera.cx, camera.cy});
  const auto c1 = ground_point(camera, pose, {camera.cx + 1.0, camera.cy});
  if (!c0 || !c1) throw Error("render: the camera does not see the ground");
  const double ratio = cv::norm(*c1 - *c0) * world_.px_per_m();
  const int level = pyramid_level_for(ratio, kMaxLevels);
  while (static_cast<int>(pyramid_.size()) <= level) {
    cv::Mat next;
    cv::pyrDown(pyramid_.back(), next);
    pyramid_.push_back(next);
  }
  const Eigen::Matrix3d h = to_pyramid_level(level) * frame_to_world;
  cv::Matx33d hm;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) hm(r, c) = h(r, c);
  cv::Mat frame;
  cv::warpPerspective(pyramid_[static_cast<size_t>(level)], frame, hm, cv::Size(camera.width, camera.height),
                      cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar(0));
  return frame;
}

}  // namespace hopnav
