// Per-stage costs of the tracking front end (Google Benchmark, part of
// hop-bench-core): pre-processing of a raw 640 x 480 frame, feature tracking
// between consecutive frames, and both translation methods of the paper.
// Frames are rendered from the embedded demo map at the demo scenario's
// height, so the figures match what the localiser sees on the demo flight.
#include <benchmark/benchmark.h>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/frame/frame_rectifier.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/motion/feature_tracker.hpp"
#include "hopnav/motion/translation.hpp"
#include "hopnav/sim/frame_renderer.hpp"
#include "hopnav/sim/trajectory.hpp"

namespace {

constexpr double kHeight = 2000.0;     // m, the demo scenario's flight height
constexpr double kStepMetres = 60.0;   // between consecutive frames
constexpr double kYaw = 0.3, kYawStep = 0.01;  // rad

const hopnav::Map& world() {
  static const hopnav::Map map = [] {
    hopnav::MapOptions o;
    o.rasters = {hopnav::source_dir() + "/data/demo/s2_tgt_2016-05-29.tif"};
    o.nodata = 0.0;
    return hopnav::build_map(o);
  }();
  return map;
}

struct FramePair {
  hopnav::CameraOptions camera;
  hopnav::CameraPose first, second;
  cv::Mat image_first, image_second;
};

const FramePair& frames() {
  static const FramePair pair = [] {
    FramePair p;
    const cv::Point2d start = world().pixel_to_local({world().width() / 2.0, world().height() / 2.0});
    p.first = {start, kHeight, hopnav::attitude_quaternion(0.02, -0.01, kYaw)};
    p.second = {start + cv::Point2d(kStepMetres, 0.0), kHeight,
                hopnav::attitude_quaternion(0.01, 0.0, kYaw + kYawStep)};
    hopnav::FrameRenderer renderer(world());
    p.image_first = renderer.render(p.camera, p.first);
    p.image_second = renderer.render(p.camera, p.second);
    return p;
  }();
  return pair;
}

std::vector<hopnav::PointPair> tracked_pairs() {
  hopnav::FeatureTracker tracker;
  tracker.track(frames().image_first);
  return tracker.track(frames().image_second);
}

void BM_RectifyFrame(benchmark::State& state) {
  const auto& f = frames();
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const int side = config.hog.window;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        hopnav::rectify_frame(f.image_first, f.camera, f.first.attitude, kHeight, world().grid().px_per_m, side));
  }
}
BENCHMARK(BM_RectifyFrame)->Unit(benchmark::kMicrosecond);

// One frame of steady tracking: the previous frame's tracks followed into
// the next frame (no detection: the tracker re-detects only when tracks thin).
// Argument: the tracking resolution in percent of the raw frame.
void BM_TrackFrame(benchmark::State& state) {
  const auto& f = frames();
  hopnav::TrackerOptions options;
  options.track_scale = static_cast<double>(state.range(0)) / 100.0;
  hopnav::FeatureTracker tracker(options);
  tracker.track(f.image_first);
  bool forward = true;
  size_t tracks = 0;
  for (auto _ : state) {
    tracks = tracker.track(forward ? f.image_second : f.image_first).size();
    forward = !forward;
  }
  state.counters["tracks"] = static_cast<double>(tracks);
}
BENCHMARK(BM_TrackFrame)->Arg(100)->Arg(50)->Unit(benchmark::kMicrosecond);

// Detection plus the first tracking step (what a reset costs).
void BM_DetectAndTrack(benchmark::State& state) {
  const auto& f = frames();
  hopnav::FeatureTracker tracker;
  for (auto _ : state) {
    tracker.reset();
    tracker.track(f.image_first);
    benchmark::DoNotOptimize(tracker.track(f.image_second));
  }
}
BENCHMARK(BM_DetectAndTrack)->Unit(benchmark::kMicrosecond);

hopnav::TranslationInput translation_input(const std::vector<hopnav::PointPair>& pairs) {
  hopnav::TranslationInput in;
  in.pairs = &pairs;
  in.camera = frames().camera;
  in.attitude_previous = frames().first.attitude;
  in.attitude_current = frames().second.attitude;
  in.dt_s = 1.0 / in.camera.rate_hz;
  const Eigen::AngleAxisd delta(in.attitude_previous.conjugate() * in.attitude_current);
  in.body_rates = delta.axis() * delta.angle() / in.dt_s;
  in.altitude_m = kHeight;
  return in;
}

void BM_TranslationByHomography(benchmark::State& state) {
  const auto pairs = tracked_pairs();
  const auto in = translation_input(pairs);
  for (auto _ : state) benchmark::DoNotOptimize(hopnav::translation_by_homography(in));
}
BENCHMARK(BM_TranslationByHomography)->Unit(benchmark::kMicrosecond);

void BM_TranslationByMotionField(benchmark::State& state) {
  const auto pairs = tracked_pairs();
  const auto in = translation_input(pairs);
  for (auto _ : state) benchmark::DoNotOptimize(hopnav::translation_by_motion_field(in));
}
BENCHMARK(BM_TranslationByMotionField)->Unit(benchmark::kMicrosecond);

}  // namespace
