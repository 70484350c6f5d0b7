#include "hopnav/motion/translation.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>

#include "hopnav/core/statistics.hpp"

namespace hopnav {
namespace {
constexpr size_t kMinPairs = 8;
constexpr double kRansacThresholdPx = 2.0;
constexpr int kTrimRounds = 2;
constexpr double kTrimMads = 3.0;

// Each pair's two rays, (x, y, 1) in normalised coordinates of the ideal
// pinhole: through the lens's distortion where the camera has one (a
// barrel lens pulls the frame's edges in, so distorted pixels would make
// every step look shorter towards them).
struct RayPair {
  Eigen::Vector3d previous, current;
};

std::vector<RayPair> rays_of(const std::vector<PointPair>& pairs, const CameraOptions& c) {
  std::vector<cv::Point2f> pixels;
  pixels.reserve(2 * pairs.size());
  for (const auto& p : pairs) pixels.push_back(p.previous), pixels.push_back(p.current);
  const std::vector<cv::Point2f> ideal = undistorted_normalised(pixels, c, c.distortion);
  std::vector<RayPair> rays;
  rays.reserve(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    rays.push_back({{ideal[2 * i].x, ideal[2 * i].y, 1.0}, {ideal[2 * i + 1].x, ideal[2 * i + 1].y, 1.0}});
  }
  return rays;
}

Eigen::Matrix3d camera_to_ned(const Eigen::Quaterniond& attitude) {
  return attitude.toRotationMatrix() * body_from_camera();
}
}  // namespace

std::optional<Eigen::Vector3d> translation_by_homography(const TranslationInput& in) {
  if (in.pairs == nullptr || in.pairs->size() < kMinPairs || !(in.altitude_m > 0.0)) return std::nullopt;
  std::vector<cv::Point2f> a, b;
  for (const auto& r : rays_of(*in.pairs, in.camera)) {
    a.emplace_back(static_cast<float>(r.previous.x()), static_cast<float>(r.previous.y()));
    b.emplace_back(static_cast<float>(r.current.x()), static_cast<float>(r.current.y()));
  }
  std::vector<uchar> inliers;
  const cv::Mat hcv = cv::findHomography(a, b, cv::RANSAC, kRansacThresholdPx / in.camera.fx, inliers);
  if (hcv.empty() || static_cast<size_t>(cv::countNonZero(inliers)) < kMinPairs) return std::nullopt;
  Eigen::Matrix3d h;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) h(r, c) = hcv.at<double>(r, c);
  // H is known up to scale: R + t n^T / d has middle singular value 1.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h);
  h /= svd.singularValues()(1);
  if ((h * Eigen::Vector3d(0, 0, 1)).z() < 0.0) h = -h;  // points in front of both views
  const Eigen::Matrix3d rc0 = camera_to_ned(in.attitude_previous), rc1 = camera_to_ned(in.attitude_current);
  const Eigen::Matrix3d r01 = rc1.transpose() * rc0;                  // camera 0 -> camera 1 axes
  const Eigen::Vector3d n0 = rc0.transpose() * Eigen::Vector3d(0, 0, 1);  // ground normal (down), camera 0
  const Eigen::Vector3d t = in.altitude_m * (h - r01) * n0;           // X1 = R X0 + t
  return Eigen::Vector3d(-rc1 * t);                                   // C1 - C0 in NED
}

std::optional<Eigen::Vector3d> translation_by_motion_field(const TranslationInput& in) {
  if (in.pairs == nullptr || in.pairs->size() < kMinPairs || !(in.altitude_m > 0.0) || !(in.dt_s > 0.0)) {
    return std::nullopt;
  }
  const Eigen::Matrix3d rc0 = camera_to_ned(in.attitude_previous);
  const Eigen::Vector3d n0 = rc0.transpose() * Eigen::Vector3d(0, 0, 1);
  const Eigen::Vector3d w = body_from_camera().transpose() * in.body_rates;  // body -> camera axes
  struct Row {
    Eigen::Vector3d a;
    double b;
  };
  std::vector<Row> rows;
  for (const auto& r : rays_of(*in.pairs, in.camera)) {
    const Eigen::Vector3d &x0 = r.previous, &x1 = r.current;
    const double depth_scale = n0.dot(x0);  // Z = h / (n . (x, y, 1))
    if (depth_scale <= 1e-6) continue;
    const double inv_z = depth_scale / in.altitude_m;
    const double x = x0.x(), y = x0.y();
    const double u = (x1.x() - x0.x()) / in.dt_s, v = (x1.y() - x0.y()) / in.dt_s;
    const double ru = x * y * w.x() - (1 + x * x) * w.y() + y * w.z();
    const double rv = (1 + y * y) * w.x() - x * y * w.y() - x * w.z();
    rows.push_back({Eigen::Vector3d(-inv_z, 0, x * inv_z), u - ru});
    rows.push_back({Eigen::Vector3d(0, -inv_z, y * inv_z), v - rv});
  }
  if (rows.size() < 2 * kMinPairs) return std::nullopt;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  std::vector<bool> use(rows.size(), true);
  for (int round = 0; round <= kTrimRounds; ++round) {
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < rows.size(); ++i) {
      if (!use[i]) continue;
      ata += rows[i].a * rows[i].a.transpose();
      atb += rows[i].a * rows[i].b;
    }
    velocity = ata.ldlt().solve(atb);
    if (round == kTrimRounds) break;
    std::vector<double> residuals;
    for (size_t i = 0; i < rows.size(); ++i) residuals.push_back(std::abs(rows[i].a.dot(velocity) - rows[i].b));
    const double mad = median(residuals) + 1e-12;
    for (size_t i = 0; i < rows.size(); ++i) use[i] = residuals[i] <= kTrimMads * mad;
  }
  if (!velocity.allFinite()) return std::nullopt;
  return Eigen::Vector3d(rc0 * velocity * in.dt_s);
}

}  // namespace hopnav
