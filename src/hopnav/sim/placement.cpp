#include "hopnav/sim/placement.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
// Candidate translations are tried on a grid of this many map pixels.
constexpr int kCandidateStepPx = 4;
// Safety margin added to each footprint, in map pixels.
constexpr double kMarginPx = 2.0;
// Frames tilted more than this are exempt from the fit (see the header).
constexpr double kMaxFitTiltDeg = 30.0;
// Windows tried when the whole path does not fit: fractions of its length.
constexpr int kWindowFractions = 10;

struct Frame {
  cv::Point2d nadir_px;  // relative to the path origin, map px (x east, y south)
  double radius_px;
  bool exempt;
};

std::vector<double> frame_times(double start, double end, double rate_hz) {
  std::vector<double> t;
  for (long k = 0;; ++k) {
    const double v = start + static_cast<double>(k) / rate_hz;
    if (v > end) break;
    t.push_back(v);
  }
  return t;
}

// Whether every frame, shifted by `offset_px`, keeps its footprint on data.
bool fits(const std::vector<Frame>& frames, size_t begin, size_t end, cv::Point2d offset_px,
          const cv::Mat& distance) {
  for (size_t stride : {size_t(16), size_t(1)}) {  // a quick subsample first
    for (size_t i = begin; i < end; i += stride) {
      if (frames[i].exempt) continue;
      const cv::Point2d p = frames[i].nadir_px + offset_px;
      const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
      if (x < 0 || y < 0 || x >= distance.cols || y >= distance.rows) return false;
      if (distance.at<float>(y, x) <= frames[i].radius_px) return false;
    }
  }
  return true;
}

}  // namespace

cv::Point2d Placement::place(double north, double east) const {
  const double a = rotation_deg * M_PI / 180.0;
  return {offset.x + east * std::cos(a) + north * std::sin(a), offset.y - east * std::sin(a) + north * std::cos(a)};
}

Eigen::Quaterniond Placement::place(const Eigen::Quaterniond& attitude) const {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rotation_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ())) * attitude;
}

CameraPose Placement::camera_pose(const Trajectory& path, double t) const {
  const PoseSample p = path.at(t);
  return {place(p.north, p.east), -p.down, place(path.attitude_at(t))};
}

nlohmann::json Placement::to_json() const {
  return {{"kind", "fit"},
          {"rotation_deg", rotation_deg},
          {"offset_east_m", offset.x},
          {"offset_north_m", offset.y},
          {"start_s", start_s},
          {"end_s", end_s},
          {"frames_exempt", frames_exempt}};
}

Placement fit_placement(const Trajectory& path, const CameraOptions& camera, double rate_hz, const Map& map,
                        const cv::Mat& valid, bool allow_time_crop) {
  cv::Mat distance;
  cv::distanceTransform(valid, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const std::vector<double> times = frame_times(path.start(), path.end(), rate_hz);
  if (times.empty()) throw Error("placement: the trajectory is shorter than one frame");
  const double ppm = map.px_per_m();
  const cv::Point2d centre(map.width() / 2.0, map.height() / 2.0);
  std::vector<cv::Point2d> candidates;  // where the path's centre may go, nearest the map centre first
  for (int y = 0; y < map.height(); y += kCandidateStepPx) {
    for (int x = 0; x < map.width(); x += kCandidateStepPx) candidates.emplace_back(x, y);
  }
  std::stable_sort(candidates.begin(), candidates.end(), [&](const cv::Point2d& a, const cv::Point2d& b) {
    return cv::norm(a - centre) < cv::norm(b - centre);
  });

  const int shortest = allow_time_crop ? 1 : kWindowFractions;
  for (int window = kWindowFractions; window >= shortest; --window) {
    const size_t length = std::max<size_t>(1, times.size() * static_cast<size_t>(window) / kWindowFractions);
    const size_t starts_step = std::max<size_t>(1, length / 4);
    for (int rotation = 0; rotation < 360; rotation += 90) {
      Placement trial;
      trial.rotation_deg = rotation;
      std::vector<Frame> frames;
      for (double t : times) {
        const CameraPose pose = trial.camera_pose(path, t);
        const Eigen::Vector3d axis = pose.attitude * Eigen::Vector3d::UnitZ();  // body down in NED
        const bool exempt = std::acos(std::clamp(axis.z(), -1.0, 1.0)) > kMaxFitTiltDeg * M_PI / 180.0;
        const auto corners = footprint(camera, pose);
        if (!corners && !exempt) {
          throw Error("placement: the camera sees above the horizon at t = " + std::to_string(t) + " s");
        }
        double r = 0.0;
        if (corners) {
          for (const auto& c : *corners) r = std::max(r, cv::norm(c - pose.east_north));
        }
        frames.push_back({cv::Point2d(pose.east_north.x * ppm, -pose.east_north.y * ppm), r * ppm + kMarginPx, exempt});
      }
      for (size_t begin = 0; begin + length <= frames.size(); begin += starts_step) {
        cv::Point2d lo(1e18, 1e18), hi(-1e18, -1e18);
        for (size_t i = begin; i < begin + length; ++i) {
          lo.x = std::min(lo.x, frames[i].nadir_px.x), lo.y = std::min(lo.y, frames[i].nadir_px.y);
          hi.x = std::max(hi.x, frames[i].nadir_px.x), hi.y = std::max(hi.y, frames[i].nadir_px.y);
        }
        const cv::Point2d middle = (lo + hi) / 2.0;
        for (const auto& c : candidates) {
          const cv::Point2d offset_px = c - middle;
          if (!fits(frames, begin, begin + length, offset_px, distance)) continue;
          // nadir_px + offset_px is the map pixel, so offset_px is the pixel of the path origin.
          trial.offset = map.pixel_to_local(offset_px);
          trial.start_s = times[begin];
          trial.frames_exempt = static_cast<int>(std::count_if(frames.begin() + static_cast<long>(begin),
                                                               frames.begin() + static_cast<long>(begin + length),
                                                               [](const Frame& f) { return f.exempt; }));
          trial.end_s = times[begin + length - 1];
          return trial;
        }
      }
    }
  }
  std::ostringstream msg;
  msg << "placement: the trajectory does not fit in the imagery: no translation or 90-degree rotation keeps "
         "the camera footprint (up to the frame corners) on pixels where both map and world have data, "
      << (allow_time_crop ? "even for a tenth of the flight; " : "") << "map " << map.width() / ppm << " x " << map.height() / ppm << " m";
  throw Error(msg.str());
}

}  // namespace hopnav
