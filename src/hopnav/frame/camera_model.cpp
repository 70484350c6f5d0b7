#include "hopnav/frame/camera_model.hpp"

#include <algorithm>
#include <opencv2/calib3d.hpp>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"

namespace hopnav {

void CameraOptions::read(JsonReader& in) {
  constexpr int kMaxSide = 10000;
  constexpr double kMaxFocal = 1e6, kMaxCentre = 1e5, kMaxRate = 1000.0;
  width = in.integer("width", width, 16, kMaxSide, "frame width, px");
  height = in.integer("height", height, 16, kMaxSide, "frame height, px");
  fx = in.number("fx", fx, 1.0, kMaxFocal, "focal length, x, px");
  fy = in.number("fy", fy, 1.0, kMaxFocal, "focal length, y, px");
  cx = in.number("cx", cx, -kMaxCentre, kMaxCentre, "principal point, x, px");
  cy = in.number("cy", cy, -kMaxCentre, kMaxCentre, "principal point, y, px");
  rate_hz = in.number("rate_hz", rate_hz, 0.01, kMaxRate, "nominal frame rate");
  constexpr double kMaxCoefficient = 100.0;
  distortion = in.numbers("distortion", distortion, -kMaxCoefficient, kMaxCoefficient,
                          "lens distortion k1 k2 p1 p2 [k3] (OpenCV's Brown model); [] = none");
  if (!distortion.empty() && distortion.size() != 4 && distortion.size() != 5) {
    throw Error("config: '" + in.key_path("distortion") + "' takes 4 or 5 coefficients (k1 k2 p1 p2 [k3])");
  }
}

nlohmann::json CameraOptions::to_json() const {
  return {{"width", width}, {"height", height}, {"fx", fx}, {"fy", fy}, {"cx", cx}, {"cy", cy}, {"rate_hz", rate_hz}, {"distortion", distortion}};
}

Eigen::Matrix3d body_from_camera() {
  Eigen::Matrix3d r;
  r << 0, -1, 0,  // body x (forward) = -camera y
      1, 0, 0,    // body y (right)   =  camera x
      0, 0, 1;    // body z (down)    =  camera z
  return r;
}

Eigen::Matrix3d ground_from_frame(const CameraOptions& c, const CameraPose& pose) {
  Eigen::Matrix3d k_inverse;
  k_inverse << 1.0 / c.fx, 0, -c.cx / c.fx, 0, 1.0 / c.fy, -c.cy / c.fy, 0, 0, 1;
  Eigen::Matrix3d ned_to_end;  // reorder (north, east, down) -> (east, north, down)
  ned_to_end << 0, 1, 0, 1, 0, 0, 0, 0, 1;
  // A ray d (east, north, down) from height h meets the ground at
  // (e + h d_e / d_d, n + h d_n / d_d): homogeneous [h 0 e; 0 h n; 0 0 1] d.
  Eigen::Matrix3d intersect;
  intersect << pose.altitude, 0, pose.east_north.x, 0, pose.altitude, pose.east_north.y, 0, 0, 1;
  return intersect * ned_to_end * pose.attitude.toRotationMatrix() * body_from_camera() * k_inverse;
}

cv::Matx33d to_matx(const Eigen::Matrix3d& h) {
  cv::Matx33d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = h(r, c);
  return m;
}

double footprint_half_per_m(const CameraOptions& c) { return std::max(c.width / c.fx, c.height / c.fy) / 2.0; }

Eigen::Matrix3d grid_from_ground(const MapGrid& g) {
  Eigen::Matrix3d m;
  m << g.px_per_m, 0, -g.origin_east * g.px_per_m - 0.5, 0, -g.px_per_m, g.origin_north * g.px_per_m - 0.5, 0, 0, 1;
  return m;
}

std::optional<cv::Point2d> ground_point(const CameraOptions& c, const CameraPose& pose, cv::Point2d pixel) {
  const Eigen::Vector3d g = ground_from_frame(c, pose) * Eigen::Vector3d(pixel.x, pixel.y, 1.0);
  if (!(g.z() > 1e-9)) return std::nullopt;  // the ray points at or above the horizon
  return cv::Point2d(g.x() / g.z(), g.y() / g.z());
}

std::optional<std::vector<cv::Point2d>> footprint(const CameraOptions& c, const CameraPose& pose) {
  std::vector<cv::Point2d> corners;
  for (const cv::Point2d p : {cv::Point2d(-0.5, -0.5), cv::Point2d(c.width - 0.5, -0.5),
                              cv::Point2d(c.width - 0.5, c.height - 0.5), cv::Point2d(-0.5, c.height - 0.5)}) {
    const auto g = ground_point(c, pose, p);
    if (!g) return std::nullopt;
    corners.push_back(*g);
  }
  return corners;
}

namespace {
// The Brown model's iterative inversion: steps and the change that ends it.
constexpr int kUndistortIterations = 40;
constexpr double kUndistortEps = 1e-9;
}  // namespace

std::vector<cv::Point2f> undistorted_normalised(const std::vector<cv::Point2f>& pixels, const CameraOptions& camera,
                                                const std::vector<double>& distortion) {
  std::vector<cv::Point2f> rays;
  rays.reserve(pixels.size());
  if (distortion.empty()) {
    for (const auto& p : pixels) rays.emplace_back((p.x - camera.cx) / camera.fx, (p.y - camera.cy) / camera.fy);
    return rays;
  }
  const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::undistortPoints(pixels, rays, k, distortion, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, kUndistortIterations,
                                       kUndistortEps));
  return rays;
}

}  // namespace hopnav
