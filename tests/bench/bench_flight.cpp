// The whole per-frame path on the demo flight (Google Benchmark, part of
// hop-bench-core): every frame of the rendered demo scenario through the
// localiser, in the three ways the project runs it. Argument:
//   0  deterministic, one thread (hop-eval, replay tests)
//   1  threaded pipeline, motion and registration on one worker
//   2  threaded pipeline, a frame's motion (rectification, optical flow) on
//      one thread while the previous frame is registered on the other
// Frames go in as fast as the pipeline takes them (no frame dropped), so
// frames/s is the throughput; median_ms is the median of a frame's own work
// (Estimate::times.total_ms), which a second thread does not shorten.
// median_cpu_ms is the median of the frame's CPU time (Estimate::times.cpu_ms,
// both stages' threads), which other processes on a shared machine cannot
// lengthen by taking the core away (they still share the caches).
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>

#include "hopnav/core/statistics.hpp"
#include "hopnav/eval/evaluator.hpp"
#include "hopnav/pipeline/localizer_pipeline.hpp"
#include "hopnav/sim/dataset_timeline.hpp"
#include "support/demo_dataset.hpp"

namespace {

struct Flight {
  const hopnav::Dataset& dataset = hopnav::test::demo_dataset();
  const hopnav::Map map = hopnav::dataset_map(dataset);
  std::vector<hopnav::PipelineInput> inputs;
  Flight() {
    hopnav::replay_dataset(dataset, [&](hopnav::PipelineInput in) { inputs.push_back(std::move(in)); });
  }
};

const Flight& flight() {
  static const Flight f;
  return f;
}

void BM_DemoFlight(benchmark::State& state) {
  // One thread inside OpenCV too: the figures are the method's, not the machine's.
  cv::setNumThreads(1);
  const Flight& f = flight();
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  const int mode = static_cast<int>(state.range(0));
  hopnav::PipelineOptions options;
  options.max_queued_images = 100000;  // every frame localised: throughput, not drops
  options.max_queued_sensor_samples = 1000000;
  options.motion_thread = mode == 2;
  std::vector<double> frame_ms;
  std::vector<double> frame_cpu_ms;
  size_t frames = 0;
  for (auto _ : state) {
    state.PauseTiming();
    // The localiser's set-up (the HOG table) is not per frame.
    hopnav::Localizer localizer(f.map, hopnav::with_dataset_camera(config, f.dataset));
    std::vector<hopnav::PipelineInput> inputs = f.inputs;
    state.ResumeTiming();
    hopnav::LocalizerPipeline pipeline(localizer, options, [&](const hopnav::PipelineOutput& o) {
      if (o.estimate.accepted) {
        frame_ms.push_back(o.estimate.times.total_ms);
        frame_cpu_ms.push_back(o.estimate.times.cpu_ms);
      }
      ++frames;
    });
    if (mode > 0) pipeline.start();
    for (auto& in : inputs) {
      pipeline.push(std::move(in));
      if (mode == 0) pipeline.drain();
    }
    if (mode > 0) {
      pipeline.stop();
    } else {
      pipeline.flush();
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(frames));
  state.counters["median_ms"] = hopnav::median(frame_ms);
  state.counters["median_cpu_ms"] = hopnav::median(frame_cpu_ms);
}
BENCHMARK(BM_DemoFlight)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
