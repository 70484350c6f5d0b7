#include "hopnav/frame/frame_rectifier.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"
#include "hopnav/core/simd_clones.hpp"
#include "hopnav/frame/pyramid_sampling.hpp"

namespace hopnav {
namespace {
constexpr int kMaxLevels = 6;
// Farther than this from the frame a mapped point is off it (and beyond
// fixed-point and int ranges).
constexpr double kFarPx = 1e6;

// Brown-Conrady distortion, as cv::projectPoints: a normalised camera
// point (x, y) -> its distorted pixel; the coefficients held by value, so
// that a loop keeps them in registers.
struct Lens {
  Lens(const CameraOptions& c, const std::vector<double>& d)
      : fx(c.fx), fy(c.fy), cx(c.cx), cy(c.cy), k1(d[0]), k2(d[1]), p1(d[2]), p2(d[3]), k3(d.size() > 4 ? d[4] : 0.0) {}
  cv::Point2f pixel(double x, double y) const {
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    return {static_cast<float>(xd * fx + cx), static_cast<float>(yd * fy + cy)};
  }
  double fx, fy, cx, cy, k1, k2, p1, p2, k3;
};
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

// Each pixel (a, b) of `map` (CV_32FC2) -> the raw frame's pixel the
// normalised-camera homography `n` and the lens put it at.
HOPNAV_SIMD_CLONES void map_through_lens(const Eigen::Matrix3d& n, const Lens& lens, cv::Mat& map) {
  const double h00 = n(0, 0), h01 = n(0, 1), h02 = n(0, 2);
  const double h10 = n(1, 0), h11 = n(1, 1), h12 = n(1, 2);
  const double h20 = n(2, 0), h21 = n(2, 1), h22 = n(2, 2);
  for (int b = 0; b < map.rows; ++b) {
    auto* row = map.ptr<cv::Point2f>(b);
    for (int a = 0; a < map.cols; ++a) {
      const double w = 1.0 / (h20 * a + h21 * b + h22);
      row[a] = lens.pixel((h00 * a + h01 * b + h02) * w, (h10 * a + h11 * b + h12) * w);
    }
  }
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
  // With lens distortion: a per-pixel map through the distortion model, then
  // only the part of the raw frame the map reads is blurred against aliasing
  // (at 1280 x 960 the whole frame's blur and a per-pixel matrix product made
  // this 1.4 ms of a frame's 6; the same pixels now in a fraction of it).
  cv::Mat map(side, side, CV_32FC2);
  out.covered = cv::Mat::zeros(side, side, CV_8U);
  const Lens lens(camera, distortion);
  // Output pixel -> normalised camera point (the intrinsics taken off the
  // homography): one division per pixel.
  Eigen::Matrix3d intrinsics;
  intrinsics << camera.fx, 0.0, camera.cx, 0.0, camera.fy, camera.cy, 0.0, 0.0, 1.0;
  const Eigen::Matrix3d n = intrinsics.inverse() * frame_from_out;
  const auto last_x = static_cast<float>(raw.cols - 1), last_y = static_cast<float>(raw.rows - 1);
  const auto cols = static_cast<float>(raw.cols), rows = static_cast<float>(raw.rows);
  // The points whose bilinear sample reads a pixel of the frame: -1 <= q < size.
  float min_x = cols, min_y = rows, max_x = -1.0f, max_y = -1.0f;
  map_through_lens(n, lens, map);
  // Apart from the arithmetic above, which the compiler then vectorises.
  for (int b = 0; b < side; ++b) {
    const auto* row = map.ptr<cv::Point2f>(b);
    uchar* covered = out.covered.ptr<uchar>(b);
    for (int a = 0; a < side; ++a) {
      const cv::Point2f q = row[a];
      if (q.x >= 0 && q.y >= 0 && q.x <= last_x && q.y <= last_y) covered[a] = 255;
      if (q.x >= -1.0f && q.y >= -1.0f && q.x < cols && q.y < rows) {
        min_x = std::min(min_x, q.x);
        min_y = std::min(min_y, q.y);
        max_x = std::max(max_x, q.x);
        max_y = std::max(max_y, q.y);
      }
    }
  }
  if (max_x < -0.5f) {
    out.image = cv::Mat::zeros(side, side, CV_8U);  // the map reads nothing of the frame
    return out;
  }
  const int read_x0 = std::max(0, static_cast<int>(std::floor(min_x)));
  const int read_y0 = std::max(0, static_cast<int>(std::floor(min_y)));
  const int read_x1 = std::min(raw.cols - 1, static_cast<int>(std::floor(max_x)) + 1);
  const int read_y1 = std::min(raw.rows - 1, static_cast<int>(std::floor(max_y)) + 1);
  // A blur of the part reads the pixels around it as the whole frame's blur
  // does (OpenCV filters a view with its parent's pixels as the border), and
  // the map moved by the part's integer origin samples it at the same places.
  const cv::Rect part(read_x0, read_y0, read_x1 - read_x0 + 1, read_y1 - read_y0 + 1);
  cv::Mat read = raw(part);
  if (level > 0) {
    cv::Mat blurred;
    cv::GaussianBlur(read, blurred, cv::Size(), 0.5 * std::pow(2.0, level));
    read = blurred;
  }
  const cv::Point2f origin(static_cast<float>(part.x), static_cast<float>(part.y));
  for (int b = 0; b < side; ++b) {
    auto* row = map.ptr<cv::Point2f>(b);
    for (int a = 0; a < side; ++a) row[a] -= origin;
  }
  cv::remap(read, out.image, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

double RectifiedFrame::coverage(int window) const {
  const int w = std::min(window, covered.cols);
  const cv::Rect centre((covered.cols - w) / 2, (covered.rows - w) / 2, w, w);
  return cv::countNonZero(covered(centre)) / static_cast<double>(w * w);
}

}  // namespace hopnav
