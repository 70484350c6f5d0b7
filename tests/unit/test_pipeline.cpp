// The stage between input and localiser: bounded queue, association of
// frames with sensors arriving in any order, threaded vs deterministic mode.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/eval/evaluator.hpp"
#include "hopnav/pipeline/input_queue.hpp"
#include "hopnav/pipeline/localizer_pipeline.hpp"
#include "hopnav/sim/dataset_timeline.hpp"
#include "support/demo_dataset.hpp"

namespace {

using hopnav::test::demo_dataset;

hopnav::ImageInput image_at(std::int64_t t) { return {t, cv::Mat(4, 4, CV_8UC1, cv::Scalar(t % 256)), {}}; }

TEST(InputQueue, DropsTheOldestImageWhenFullAndCountsIt) {
  hopnav::InputQueue q(2, 100);
  q.push(image_at(1));
  q.push(hopnav::AttitudeInput{2});
  q.push(image_at(3));
  q.push(image_at(4));  // pushes out image 1, not the attitude
  EXPECT_EQ(q.counters().images_dropped, 1u);
  EXPECT_EQ(q.counters().sensors_dropped, 0u);
  std::vector<std::int64_t> order;
  while (auto in = q.try_pop()) order.push_back(std::visit([](const auto& x) { return x.t_ns; }, *in));
  EXPECT_EQ(order, (std::vector<std::int64_t>{2, 3, 4}));
}

TEST(InputQueue, BoundsSensorSamplesSeparately) {
  hopnav::InputQueue q(10, 3);
  for (int t = 0; t < 5; ++t) q.push(hopnav::AltitudeInput{t, 100.0});
  q.push(image_at(9));
  EXPECT_EQ(q.counters().sensors_dropped, 2u);
  EXPECT_EQ(q.size(), 4u);
  EXPECT_THROW(hopnav::InputQueue(0, 1), hopnav::Error);
}

TEST(InputQueue, PopTimesOutAndCloseWakesIt) {
  hopnav::InputQueue q(1, 1);
  EXPECT_FALSE(q.pop(std::chrono::milliseconds(10)).has_value());
  q.close();
  q.push(image_at(1));  // ignored after close
  EXPECT_FALSE(q.pop(std::chrono::milliseconds(1000)).has_value());
}

struct PipelineRun {
  std::vector<hopnav::Estimate> estimates;
  hopnav::PipelineCounters counters;
};

// Replays the demo dataset through a pipeline; `reorder` shuffles the inputs
// within windows of a few seconds, as separate topics may deliver them.
// `motion_thread` (threaded mode): motion and registration on two threads.
PipelineRun run_pipeline(const hopnav::Dataset& d, bool threaded, bool reorder, size_t frames,
                         bool motion_thread = true) {
  const hopnav::Map map = hopnav::dataset_map(d);
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  hopnav::Localizer localizer(map, hopnav::with_dataset_camera(config, d));
  hopnav::PipelineOptions options;
  options.max_queued_images = 1000;  // no drops: outputs are compared frame by frame
  options.max_queued_sensor_samples = 100000;
  options.motion_thread = motion_thread;
  PipelineRun run;
  hopnav::LocalizerPipeline pipeline(localizer, options,
                                     [&](const hopnav::PipelineOutput& o) { run.estimates.push_back(o.estimate); });
  std::vector<hopnav::PipelineInput> inputs;
  hopnav::Dataset part = d;
  part.frames.resize(frames);
  hopnav::replay_dataset(part, [&](hopnav::PipelineInput in) { inputs.push_back(std::move(in)); });
  if (reorder) {
    // Images arrive late (large samples), sensors of one stream stay in order.
    // Each image comes 2 s late, after the sensors of those 2 s.
    std::vector<hopnav::PipelineInput> late;
    std::vector<hopnav::PipelineInput> images, sensors;
    for (auto& in : inputs) (std::holds_alternative<hopnav::ImageInput>(in) ? images : sensors).push_back(std::move(in));
    size_t s = 0;
    const auto t_of = [](const hopnav::PipelineInput& in) { return std::visit([](const auto& x) { return x.t_ns; }, in); };
    for (auto& img : images) {
      const std::int64_t due = t_of(img) + 2000000000;
      while (s < sensors.size() && t_of(sensors[s]) <= due) late.push_back(std::move(sensors[s++]));
      late.push_back(std::move(img));
    }
    while (s < sensors.size()) late.push_back(std::move(sensors[s++]));
    inputs = std::move(late);
  }
  if (threaded) pipeline.start();
  for (auto& in : inputs) {
    pipeline.push(std::move(in));
    if (!threaded) pipeline.drain();
  }
  if (threaded) {
    pipeline.stop();
  } else {
    pipeline.flush();
  }
  run.counters = pipeline.counters();
  return run;
}

void expect_same(const PipelineRun& a, const PipelineRun& b) {
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  for (size_t k = 0; k < a.estimates.size(); ++k) {
    EXPECT_EQ(a.estimates[k].t_ns, b.estimates[k].t_ns) << k;
    EXPECT_EQ(a.estimates[k].state, b.estimates[k].state) << k;
    EXPECT_EQ(a.estimates[k].map_px, b.estimates[k].map_px) << k;
  }
}

TEST(LocalizerPipeline, SameAsTheEvaluatorInEveryMode) {
  const hopnav::Dataset& d = demo_dataset();
  constexpr size_t kFrames = 40;
  const hopnav::Map map = hopnav::dataset_map(d);
  hopnav::Dataset part = d;
  part.frames.resize(kFrames);
  const auto report = hopnav::run_method("hop", part, map, hopnav::HopConfig::from_preset("hopnav"), nullptr);
  PipelineRun in_order = run_pipeline(d, false, false, kFrames);
  ASSERT_EQ(in_order.estimates.size(), kFrames);
  int positions = 0;
  for (size_t k = 0; k < kFrames; ++k) {
    EXPECT_EQ(in_order.estimates[k].map_px, report.frames[k].estimate.map_px) << k;
    positions += in_order.estimates[k].has_position;
  }
  EXPECT_GT(positions, 30);
  expect_same(in_order, run_pipeline(d, false, true, kFrames));  // images 2 s late
  expect_same(in_order, run_pipeline(d, true, true, kFrames, false));  // on its own thread
  expect_same(in_order, run_pipeline(d, true, true, kFrames, true));   // motion a frame ahead on a second
  EXPECT_EQ(in_order.counters.images_received, kFrames);
  EXPECT_EQ(in_order.counters.images_localised, kFrames);
  EXPECT_EQ(in_order.counters.images_dropped_queue, 0u);
}

TEST(LocalizerPipeline, ImagesWithoutSensorsAreReleasedAndRejected) {
  const hopnav::Dataset& d = demo_dataset();
  const hopnav::Map map = hopnav::dataset_map(d);
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  hopnav::Localizer localizer(map, hopnav::with_dataset_camera(config, d));
  hopnav::PipelineOptions options;
  options.max_held_images = 2;
  std::vector<hopnav::PipelineOutput> outs;
  hopnav::LocalizerPipeline pipeline(localizer, options, [&](const hopnav::PipelineOutput& o) { outs.push_back(o); });
  const cv::Mat grey = cv::imread(d.frame_path(d.frames[0]), cv::IMREAD_GRAYSCALE);
  for (int k = 0; k < 5; ++k) {
    pipeline.push(hopnav::ImageInput{(k + 1) * 1000000000LL, grey, std::chrono::steady_clock::now()});
    pipeline.drain();
  }
  // Two stay held for sensors that never come; the older three went through.
  ASSERT_EQ(outs.size(), 3u);
  for (const auto& o : outs) {
    EXPECT_FALSE(o.estimate.accepted);
    EXPECT_EQ(o.estimate.reason, hopnav::Reason::no_attitude_at_frame_time);
  }
  EXPECT_EQ(outs.back().rejected.at("no_attitude_at_frame_time"), 3);
  pipeline.flush();
  EXPECT_EQ(outs.size(), 5u);
}

}  // namespace
