#include "hopnav/sim/frame_renderer.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"
#include "hopnav/frame/pyramid_sampling.hpp"

namespace hopnav {
namespace {
constexpr int kMaxLevels = 8;
// Fixed-point steps of a ray's crossing with the terrain: each moves the
// crossing to the height found under the last one; it converges where the
// slope times the ray's tangent is below 1 (any slope under 45 degrees seen
// within 45 degrees of the nadir), to centimetres in a handful of steps.
constexpr int kTerrainSteps = 8;
// Where it has not converged by then (tree crowns' flanks are steeper), the
// steps go on half as long, which converges for slopes times tangent up to
// 3; the crossing found is still one crossing, not the first along the ray
// (the canopy hides no ground behind it: docs/simulator.md).
constexpr int kDampedSteps = 24;
constexpr double kDamping = 0.5;
constexpr double kConvergedM = 0.01;
// A ray this close to the horizon sees nothing of the world.
constexpr double kMinDown = 1e-6;

// Camera axes into (east, north, down).
Eigen::Matrix3d end_from_camera(const CameraPose& pose) {
  Eigen::Matrix3d ned_to_end;
  ned_to_end << 0, 1, 0, 1, 0, 0, 0, 0, 1;
  return ned_to_end * pose.attitude.toRotationMatrix() * body_from_camera();
}

// Where a ray (east, north, down) from the camera meets the ground.
std::optional<cv::Point2d> cast(const CameraPose& pose, const Eigen::Vector3d& d, const Terrain* terrain) {
  if (d.z() < kMinDown) return std::nullopt;
  double ground = terrain ? terrain->height_at(pose.east_north) : 0.0;
  cv::Point2d hit;
  const auto along = [&](double height) {
    const double s = (pose.altitude - height) / d.z();
    return std::make_pair(s > 0.0, pose.east_north + cv::Point2d(s * d.x(), s * d.y()));
  };
  for (int step = 0; step < (terrain ? kTerrainSteps : 1); ++step) {
    const auto [seen, at] = along(ground);
    if (!seen) return std::nullopt;  // the ground is above the camera
    hit = at;
    if (terrain) ground = terrain->height_at(hit);
  }
  if (terrain == nullptr) return hit;
  for (int step = 0; step < kDampedSteps; ++step) {
    const auto [seen, at] = along(ground);
    if (!seen) return std::nullopt;
    if (cv::norm(at - hit) < kConvergedM) break;
    hit += kDamping * (at - hit);
    ground = terrain->height_at(hit);
  }
  return hit;
}
}  // namespace

FrameRenderer::FrameRenderer(const Map& world) : world_(world) {
  pyramid_.push_back(world.colour().empty() ? world.grey() : world.colour());
}

const cv::Mat& FrameRenderer::level(int index) {
  while (static_cast<int>(pyramid_.size()) <= index) {
    cv::Mat next;
    cv::pyrDown(pyramid_.back(), next);
    pyramid_.push_back(next);
  }
  return pyramid_[static_cast<size_t>(index)];
}

cv::Mat FrameRenderer::render(const CameraOptions& camera, const CameraPose& pose) {
  const Eigen::Matrix3d frame_to_world = grid_from_ground(world_.grid()) * ground_from_frame(camera, pose);
  // World pixels per frame pixel at the principal point.
  const auto c0 = ground_point(camera, pose, {camera.cx, camera.cy});
  const auto c1 = ground_point(camera, pose, {camera.cx + 1.0, camera.cy});
  if (!c0 || !c1) throw Error("render: the camera does not see the ground");
  const double ratio = cv::norm(*c1 - *c0) * world_.px_per_m();
  const int index = pyramid_level_for(ratio, kMaxLevels);
  const cv::Mat& source = level(index);
  cv::Mat frame;
  cv::warpPerspective(source, frame, to_matx(to_pyramid_level(index) * frame_to_world),
                      cv::Size(camera.width, camera.height), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  return frame;
}

const cv::Mat& FrameRenderer::undistorted_rays(const CameraOptions& camera, const std::vector<double>& distortion) {
  const cv::Size size(camera.width, camera.height);
  if (!rays_.empty() && rays_size_ == size && rays_distortion_ == distortion) return rays_;
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<size_t>(size.area()));
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u) pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
  const std::vector<cv::Point2f> rays = undistorted_normalised(pixels, camera, distortion);
  rays_ = cv::Mat(rays, true).reshape(2, size.height);
  rays_size_ = size;
  rays_distortion_ = distortion;
  return rays_;
}

cv::Mat FrameRenderer::render(const CameraOptions& camera, const PoseAt& pose_at, const RenderEffects& effects) {
  const CameraPose centre_pose = pose_at(0.0);
  // The pyramid level from the ground resolution at the principal point.
  const Eigen::Matrix3d centre_axes = end_from_camera(centre_pose);
  const auto c0 = cast(centre_pose, centre_axes * Eigen::Vector3d(0, 0, 1), effects.terrain);
  const auto c1 = cast(centre_pose, centre_axes * Eigen::Vector3d(1.0 / camera.fx, 0, 1), effects.terrain);
  if (!c0 || !c1) throw Error("render: the camera does not see the ground");
  const int index = pyramid_level_for(cv::norm(*c1 - *c0) * world_.px_per_m(), kMaxLevels);
  const Eigen::Matrix3d to_level = to_pyramid_level(index) * grid_from_ground(world_.grid());

  const cv::Mat& rays = undistorted_rays(camera, effects.distortion);
  cv::Mat map_x(camera.height, camera.width, CV_32F), map_y(camera.height, camera.width, CV_32F);
  const double middle_row = (camera.height - 1) / 2.0;
  for (int v = 0; v < camera.height; ++v) {
    const CameraPose pose = effects.line_delay_s == 0.0 ? centre_pose : pose_at((v - middle_row) * effects.line_delay_s);
    const Eigen::Matrix3d axes = end_from_camera(pose);
    const cv::Vec2f* ray = rays.ptr<cv::Vec2f>(v);
    float* mx = map_x.ptr<float>(v);
    float* my = map_y.ptr<float>(v);
    for (int u = 0; u < camera.width; ++u) {
      const auto hit = cast(pose, axes * Eigen::Vector3d(ray[u][0], ray[u][1], 1.0), effects.terrain);
      if (!hit) {
        mx[u] = my[u] = -1e6F;  // outside the world: the border's black
        continue;
      }
      const Eigen::Vector3d p = to_level * Eigen::Vector3d(hit->x, hit->y, 1.0);
      mx[u] = static_cast<float>(p.x());
      my[u] = static_cast<float>(p.y());
    }
  }
  cv::Mat frame;
  cv::remap(level(index), frame, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return frame;
}

cv::Point2d FrameRenderer::image_motion(const CameraOptions& camera, const PoseAt& pose_at, double exposure_s,
                                        const Terrain* terrain) {
  const CameraPose now = pose_at(0.0);
  const auto hit = cast(now, end_from_camera(now) * Eigen::Vector3d(0, 0, 1), terrain);
  if (!hit) return {};
  const double ground = terrain ? terrain->height_at(*hit) : 0.0;
  auto project = [&](const CameraPose& p) {
    const Eigen::Vector3d v(hit->x - p.east_north.x, hit->y - p.east_north.y, p.altitude - ground);
    const Eigen::Vector3d c = end_from_camera(p).transpose() * v;
    return cv::Point2d(camera.fx * c.x() / c.z() + camera.cx, camera.fy * c.y() / c.z() + camera.cy);
  };
  return project(pose_at(exposure_s / 2.0)) - project(pose_at(-exposure_s / 2.0));
}

}  // namespace hopnav
