// Per-stage costs of the registration core on the embedded demo map (Google
// Benchmark). Run: build/bin/hop-bench-core [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/features/cfog.hpp"
#include "hopnav/features/descriptor_distance.hpp"
#include "hopnav/features/window_descriptor.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/localizer/matcher.hpp"
#include "hopnav/search/global_search.hpp"
#include "hopnav/search/particle_search.hpp"

namespace {

const hopnav::Map& demo_map() {
  static const hopnav::Map map = [] {
    hopnav::MapOptions o;
    o.rasters = {hopnav::source_dir() + "/data/demo/s2_ref_2016-06-08.tif"};
    o.nodata = 0.0;
    return hopnav::build_map(o);
  }();
  return map;
}

hopnav::HogOptions hog_of(const std::string& preset) { return hopnav::HopConfig::from_preset(preset).hog; }

void BM_MapBuild(benchmark::State& state) {
  hopnav::MapOptions o;
  o.rasters = {hopnav::source_dir() + "/data/demo/s2_ref_2016-06-08.tif"};
  o.nodata = 0.0;
  for (auto _ : state) benchmark::DoNotOptimize(hopnav::build_map(o));
}
BENCHMARK(BM_MapBuild)->Unit(benchmark::kMillisecond);

void BM_HogTableBuild(benchmark::State& state, const std::string& preset) {
  size_t bytes = 0;
  for (auto _ : state) {
    hopnav::HogLookupTable table(demo_map().grey(), hog_of(preset));
    bytes = table.memory_bytes();
    benchmark::DoNotOptimize(table.block(0, 0));
  }
  const double mpx = demo_map().width() * static_cast<double>(demo_map().height()) / 1e6;
  state.counters["table_MiB"] = static_cast<double>(bytes) / 1048576.0;
  state.counters["map_Mpx"] = mpx;
  state.counters["s_per_Mpx"] = benchmark::Counter(mpx, benchmark::Counter::kIsIterationInvariantRate |
                                                             benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_HogTableBuild, paper, std::string("paper"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_HogTableBuild, hopnav, std::string("hopnav"))->Unit(benchmark::kMillisecond);

void BM_FrameDescriptor(benchmark::State& state, const std::string& preset) {
  const hopnav::WindowDescriptor descriptor(hog_of(preset));  // as the registrar holds it
  for (auto _ : state) {
    benchmark::DoNotOptimize(descriptor.compute(demo_map().grey(), {300, 300}));
  }
}
BENCHMARK_CAPTURE(BM_FrameDescriptor, paper, std::string("paper"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FrameDescriptor, hopnav, std::string("hopnav"))->Unit(benchmark::kMicrosecond);

void BM_DistanceFromTable(benchmark::State& state, const std::string& preset) {
  const hopnav::HogOptions hog = hog_of(preset);
  const hopnav::HogLookupTable table(demo_map().grey(), hog);
  const hopnav::FrameDescriptor frame(hopnav::compute_window_descriptor(demo_map().grey(), {300, 300}, hog));
  int x = 280;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hopnav::hog_distance_at(table, x, 300, frame));
    x = x == 320 ? 280 : x + 1;
  }
}
BENCHMARK_CAPTURE(BM_DistanceFromTable, paper, std::string("paper"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_DistanceFromTable, hopnav, std::string("hopnav"))->Unit(benchmark::kMicrosecond);

// `outlier`: no level accepts (distance threshold 0, and the prediction
// 100 px from where the frame is, so that no node matches it exactly), so the
// coarse and then the fine level run; the fine level costs the difference.
void BM_ParticleSearch(benchmark::State& state, const std::string& preset, bool outlier) {
  hopnav::HopConfig c = hopnav::HopConfig::from_preset(preset);
  if (outlier) c.search.distance_threshold = 0.0;
  hopnav::HogTileCache table(demo_map().grey(), c.hog, c.hog_cache);
  hopnav::ParticleSearch search(table, c.search);
  const hopnav::FrameDescriptor frame(hopnav::compute_window_descriptor(demo_map().grey(), {300, 300}, c.hog));
  hopnav::SearchResult r;
  const cv::Point2d predicted(outlier ? 407.0 : 307.0, 294.0);
  for (auto _ : state) benchmark::DoNotOptimize(r = search.search(frame, predicted));
  state.counters["distances"] = r.evaluated;
  state.counters["fine"] = r.level == hopnav::SearchLevel::fine ? 1 : 0;
}
BENCHMARK_CAPTURE(BM_ParticleSearch, paper, std::string("paper"), false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ParticleSearch, hopnav, std::string("hopnav"), false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ParticleSearch, paper_outlier, std::string("paper"), true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ParticleSearch, hopnav_outlier, std::string("hopnav"), true)->Unit(benchmark::kMicrosecond);

void BM_GlobalSearch(benchmark::State& state) {
  hopnav::GlobalSearchOptions o;
  o.pyramid_levels = static_cast<int>(state.range(0));
  hopnav::GlobalSearch g(demo_map().grey(), demo_map().valid(), o);
  const cv::Mat frame = demo_map().grey()(cv::Rect(300, 300, 192, 192)).clone();
  for (auto _ : state) benchmark::DoNotOptimize(g.locate(frame));
}
BENCHMARK(BM_GlobalSearch)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The CFOG descriptor of a rectified frame (window + margins), and the whole
// local match (frame and map cubes, coarse-to-fine correlation) for each
// window side of the per-frame geometry.
void BM_CfogCube(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0)) + 16;
  const cv::Mat frame = demo_map().grey()(cv::Rect(300, 300, side, side)).clone();
  for (auto _ : state) benchmark::DoNotOptimize(hopnav::cfog_cube(frame, hopnav::CfogOptions{}));
}
BENCHMARK(BM_CfogCube)->Arg(96)->Arg(192)->Unit(benchmark::kMicrosecond);

void BM_CfogLocalMatch(benchmark::State& state) {
  hopnav::HopConfig c = hopnav::HopConfig::from_preset("hopnav");
  c.hog.window = static_cast<int>(state.range(0));
  c.hog.cell = c.hog.window / 12;
  c.hog.block = 2 * c.hog.cell;
  c.hog.stride = c.hog.cell;
  hopnav::Registrar registrar(demo_map(), c);
  const auto matcher = hopnav::make_matcher(demo_map(), c, c.localizer, registrar);
  hopnav::RectifiedFrame f;
  const int side = c.hog.window + 16;
  f.image = demo_map().grey()(cv::Rect(300, 300, side, side)).clone();
  f.covered = cv::Mat(f.image.size(), CV_8U, cv::Scalar(255));
  const cv::Point2d truth = registrar.centre_of(cv::Point2d(308, 308));
  for (auto _ : state) benchmark::DoNotOptimize(matcher->match_near(f, truth + cv::Point2d(7, -5)));
}
BENCHMARK(BM_CfogLocalMatch)->Arg(96)->Arg(144)->Arg(192)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
