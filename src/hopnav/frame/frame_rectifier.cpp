#include "hopnav/frame/frame_rectifier.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"
#include "hopnav/frame/pyramid_sampling.hpp"

namespace hopnav {
namespace {
constexpr int kMaxLevels = 6;

// Pinhole pixel -> distorted pixel (Brown-Conrady), as cv::projectPoints.
cv::Point2f distort(double u, double v, const CameraOptions& c, const std::vector<double>& d) {
  const double x = (u - c.cx) / c.fx, y = (v - c.cy) / c.fy;
  const double r2 = x * x + y * y;
  const double k1 = d[0], k2 = d[1], p1 = d[2], p2 = d[3], k3 = d.size() > 4 ? d[4] : 0.0;
  const double radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  return {static_cast<float>(xd * c.fx + c.cx), static_cast<float>(yd * c.fy + c.cy)};
}
// Output pixels the raw frame covers: the image of the frame's rectangle, a
// convex quadrilateral when all its corners are in front of the camera
// (microseconds, where warping an all-255 frame cost a third of the stage).
// Otherwise (a horizon in view) each output pixel is mapped back.
cv::Mat covered_by(const Eigen::Matrix3d& frame_from_out, cv::Size raw, int side) {
  cv::Mat covered = cv::Mat::zeros(side, side, CV_8U);
  const Eigen::Matrix3d out_from_frame = frame_from_out.inverse();
  // The homography's overall sign is arbitrary: the output's centre (the
  // nadir point or a ground point the frame sees) says which sign "in front
  // of the camera" has.
  const double c = (side - 1) / 2.0;
  const double front = (frame_from_out * Eigen::Vector3d(c, c, 1.0)).z() > 0.0 ? 1.0 : -1.0;
  // Sub-pixel vertices: fillConvexPoly takes fixed-point coordinates; far
  // corners are clipped by it, but must not overflow them.
  constexpr int kShiftBits = 4;
  constexpr double kOne = 1 << kShiftBits;
  constexpr double kFarPx = 1e6;
  // Pixel centres are integers, so the frame's edge is half a pixel out.
  const double w = raw.width - 0.5, h = raw.height - 0.5;
  std::vector<cv::Point> quad;
  for (const auto& [u, v] : {std::pair{-0.5, -0.5}, {w, -0.5}, {w, h}, {-0.5, h}}) {
    const Eigen::Vector3d p = out_from_frame * Eigen::Vector3d(u, v, 1.0);
    const double x = p.x() / p.z(), y = p.y() / p.z();
    if (p.z() * front <= 0.0 || std::abs(x) > kFarPx || std::abs(y) > kFarPx) {
      quad.clear();
      break;
    }
    quad.emplace_back(static_cast<int>(std::lround(x * kOne)), static_cast<int>(std::lround(y * kOne)));
  }
  if (!quad.empty()) {
    cv::fillConvexPoly(covered, quad, cv::Scalar(255), cv::LINE_8, kShiftBits);
    return covered;
  }
  for (int b = 0; b < side; ++b) {
    for (int a = 0; a < side; ++a) {
      const Eigen::Vector3d q = frame_from_out * Eigen::Vector3d(a, b, 1.0);
      const double u = q.x() / q.z(), v = q.y() / q.z();
      if (q.z() * front > 0.0 && u >= -0.5 && v >= -0.5 && u < w && v < h) covered.at<uchar>(b, a) = 255;
    }
  }
  return covered;
}

}  // namespace

RectifiedFrame rectify_frame(const cv::Mat& raw, const CameraOptions& camera, const Eigen::Quaterniond& attitude,
                             double altitude_m, double px_per_m, int side, const std::vector<double>& distortion,
                             cv::Point2d centre_m) {
  if (raw.type() != CV_8UC1 || raw.cols != camera.width || raw.rows != camera.height) {
    throw Error("frame: expected " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                " 8-bit grey");
  }
  if (!distortion.empty() && distortion.size() != 4 && distortion.size() != 5) {
    throw Error("frame: distortion needs k1 k2 p1 p2 [k3]");
  }
  const CameraPose pose{{0.0, 0.0}, altitude_m, attitude};
  const Eigen::Matrix3d ground_from_frame_h = ground_from_frame(camera, pose);
  // Output pixel (a, b) -> ground (east, north) metres from the nadir point.
  const double c = (side - 1) / 2.0;
  Eigen::Matrix3d ground_from_out;
  ground_from_out << 1.0 / px_per_m, 0, centre_m.x - c / px_per_m, 0, -1.0 / px_per_m, centre_m.y + c / px_per_m, 0,
      0, 1;
  Eigen::Matrix3d frame_from_out = ground_from_frame_h.inverse() * ground_from_out;

  // Raw pixels per output pixel at the centre: choose the pyramid level.
  const Eigen::Vector3d p0 = frame_from_out * Eigen::Vector3d(c, c, 1), p1 = frame_from_out * Eigen::Vector3d(c + 1, c, 1);
  const double ratio = (p1.head<2>() / p1.z() - p0.head<2>() / p0.z()).norm();
  const int level = pyramid_level_for(ratio, kMaxLevels);

  RectifiedFrame out;
  cv::Mat source = raw;
  if (distortion.empty()) {
    for (int i = 0; i < level; ++i) cv::pyrDown(source, source);
    cv::warpPerspective(source, out.image, to_matx(to_pyramid_level(level) * frame_from_out), cv::Size(side, side), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                        cv::BORDER_CONSTANT, cv::Scalar(0));
    out.covered = covered_by(frame_from_out, raw.size(), side);
    return out;
  }
  // With lens distortion: a per-pixel map through the distortion model.
  cv::Mat blurred = raw;
  if (level > 0) cv::GaussianBlur(raw, blurred, cv::Size(), 0.5 * std::pow(2.0, level));
  cv::Mat map(side, side, CV_32FC2);
  out.covered = cv::Mat::zeros(side, side, CV_8U);
  for (int b = 0; b < side; ++b) {
    for (int a = 0; a < side; ++a) {
      const Eigen::Vector3d p = frame_from_out * Eigen::Vector3d(a, b, 1);
      const cv::Point2f q = distort(p.x() / p.z(), p.y() / p.z(), camera, distortion);
      map.at<cv::Point2f>(b, a) = q;
      if (q.x >= 0 && q.y >= 0 && q.x <= raw.cols - 1 && q.y <= raw.rows - 1) out.covered.at<uchar>(b, a) = 255;
    }
  }
  cv::remap(blurred, out.image, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

double RectifiedFrame::coverage(int window) const {
  const int w = std::min(window, covered.cols);
  const cv::Rect centre((covered.cols - w) / 2, (covered.rows - w) / 2, w, w);
  return cv::countNonZero(covered(centre)) / static_cast<double>(w * w);
}

}  // namespace hopnav
