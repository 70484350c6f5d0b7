#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/frame/camera_model.hpp"
#include "hopnav/frame/frame_rectifier.hpp"
#include "hopnav/geo/map.hpp"
#include "hopnav/localizer/localizer_options.hpp"
#include "hopnav/localizer/sensor_buffer.hpp"
#include "hopnav/motion/feature_tracker.hpp"
#include "hopnav/search/registrar.hpp"

namespace hopnav {

enum class TrackState { initialising, registered, predicted, lost };
std::string to_string(TrackState state);

struct StageTimes {
  double rectify_ms = 0, flow_ms = 0, search_ms = 0, global_ms = 0, total_ms = 0;
  double cpu_ms = 0;  // CPU time of the threads that worked on the frame (total_ms is wall time)
};

// The localiser's answer to one frame.
struct Estimate {
  std::int64_t t_ns = 0;
  bool accepted = false;       // false: the frame was rejected, see reason
  std::string reject_reason;
  TrackState state = TrackState::initialising;
  bool has_position = false;   // false until the first fix
  SearchLevel level = SearchLevel::none;
  cv::Point2d map_px;          // the UAV's position (the point below the camera)
  LatLon position;
  double md = 1.0, psr = 0.0;
  double sigma_m = 0.0;        // horizontal 1-sigma; covariance = sigma^2 I (east, north)
  int evaluated = 0;
  int tracks = 0;              // point pairs behind the prediction
  StageTimes times;
};

// What the first stage makes of a frame, for the second: the frame made to
// look like the map and the optical-flow step since the previous frame. It
// depends only on the frames and sensors, never on where the track is, so
// the next frame's motion can be found while this one is registered.
struct FrameMotion {
  std::int64_t t_ns = 0;
  std::string reject_reason;  // not empty: the frame is rejected
  std::vector<std::string> notes;  // counted reasons that do not reject it
  RectifiedFrame rectified;
  bool can_register = false;  // the rectified frame covers the window
  bool gap = false;           // the previous frame is more than max_frame_gap_s old
  double gap_s = 0.0;
  cv::Point2d step_px;        // map pixels (0 without a previous frame)
  double step_sigma_m = 0.0;  // its 1-sigma (kNoFlowSigmaM when the flow failed)
  int tracks = 0;
  StageTimes times;
};

// HOP as one object: raw frame + attitude + altitude in, geo-position out.
// Feed sensors in time order through feed_attitude/feed_altitude and frames
// through feed_image; attitude and altitude are interpolated to the frame's
// time. Single-threaded and deterministic: the same inputs give the same
// outputs. Bad input is rejected with a reason and counted; it never changes
// the state.
// feed_image is two stages: motion() (validation, rectification, optical
// flow; owns the tracker and the sensor buffers) then register_motion() (the
// search and the track's state). A pipeline may run them on two threads, one
// frame apart: motion() of frame k+1 alongside register_motion() of frame k,
// with the same results as in turn. Sensors are fed on motion()'s thread.
class Localizer {
 public:
  Localizer(const Map& map, const HopConfig& config, const LocalizerOptions& options, const CameraOptions& camera);

  bool feed_attitude(std::int64_t t_ns, const Eigen::Quaterniond& attitude, const Eigen::Vector3d& body_rates);
  bool feed_altitude(std::int64_t t_ns, double altitude_m);
  Estimate feed_image(std::int64_t t_ns, const cv::Mat& grey);
  FrameMotion motion(std::int64_t t_ns, const cv::Mat& grey);
  Estimate register_motion(const FrameMotion& m);

  // Counts by reason, so far (a copy: the stages count from their threads).
  std::map<std::string, int> rejected() const;
  TrackState state() const { return state_; }

 private:
  Estimate reject(Estimate e, const std::string& reason);
  void count(const std::string& reason);
  FrameMotion reject_motion(FrameMotion m, const std::string& reason) const;
  bool register_near(const cv::Mat& rectified, cv::Point2d predicted, Estimate& e);
  bool register_by_ncc(const cv::Mat& rectified, cv::Point2d predicted, Estimate& e);
  bool register_by_features(const cv::Mat& rectified, cv::Point2d predicted, Estimate& e);
  bool register_global(const cv::Mat& rectified, Estimate& e, double radius_m = 0.0);
  // The current state, position and 1-sigma into an estimate.
  void describe_state(Estimate& e) const;
  void describe(Estimate& e, TrackState state, cv::Point2d position_px, double sigma_m) const;
  bool md_rose(double md) const;
  // The prediction's 1-sigma after one more flow step of 1-sigma step_sigma_m.
  double grown_sigma(double sigma_m, double step_sigma_m) const;
  void mark_fixed();
  void remember_md(double md);

  const Map& map_;
  HopConfig config_;
  LocalizerOptions options_;
  CameraOptions camera_;
  Registrar registrar_;
  cv::Mat map_signal_;  // the map as the gradient_ncc matcher compares it
  std::optional<FeatureSearch> feature_search_;  // matcher "orb" / "sift"
  FeatureTracker tracker_;
  AttitudeBuffer attitude_;
  ScalarBuffer altitude_;
  mutable std::mutex rejected_mutex_;
  std::map<std::string, int> rejected_;

  // The motion stage's own state.
  std::int64_t last_frame_ns_ = -1;
  bool have_previous_ = false;
  AttitudeReading previous_attitude_;
  double previous_altitude_ = 0.0;

  // The registration stage's: the track.
  TrackState state_ = TrackState::initialising;
  cv::Point2d position_px_;
  double sigma_m_ = 0.0;
  int failures_ = 0;
  std::deque<double> recent_md_;  // MDs of the last fixes
  // Since the last fix every frame's flow carried the track (no frame gap),
  // so even a lost track is a place to fall back to.
  bool held_by_flow_ = false;
  // An unconfirmed re-initialisation and the track it replaced.
  bool tentative_ = false;
  bool tentative_jump_ = false;  // it lies beyond the local search's reach of the track
  TrackState fallback_state_ = TrackState::predicted;
  cv::Point2d fallback_px_;
  double fallback_sigma_m_ = 0.0;
  int fallback_failures_ = 0;
};

}  // namespace hopnav
