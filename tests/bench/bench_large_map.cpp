// Search stages on a large map (Google Benchmark, part of hop-bench-core):
// the local search (coarse level; an outlier frame's coarse and fine levels)
// and the whole-map global search, on a mosaic from hop-make-large-map.
// HOPNAV_BENCH_LARGE_MAP names its folder (default build/large/64, which
// `bash scripts/bench-scale.sh 64` makes from ../shared); without it these
// benchmarks say so and are skipped. Frames are second-date crops.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <opencv2/core/utility.hpp>

#include "hopnav/config/hop_config.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/search/registrar.hpp"

namespace {

// Frames are cut with the localiser's default margin around the window.
constexpr int kFrameMargin = 8;

struct LargeMap {
  std::string error;  // why there is none
  std::unique_ptr<hopnav::Map> map, world;
};

const LargeMap& large_map() {
  static const LargeMap m = [] {
    LargeMap out;
    const char* env = std::getenv("HOPNAV_BENCH_LARGE_MAP");
    const std::filesystem::path dir = env ? env : hopnav::source_dir() + "/build/large/64";
    if (!std::filesystem::exists(dir / "map.tif") || !std::filesystem::exists(dir / "world.tif")) {
      out.error = "no mosaic in " + dir.string() + " (bash scripts/bench-scale.sh 64, or set HOPNAV_BENCH_LARGE_MAP)";
      return out;
    }
    auto options_for = [&](const char* name) {
      hopnav::MapOptions o;
      o.rasters = {(dir / (std::string(name) + ".tif")).string()};
      o.px_per_m = 3.15;
      o.cache_file = (dir / (std::string(name) + ".hopmap")).string();
      return o;
    };
    out.map = std::make_unique<hopnav::Map>(hopnav::build_map(options_for("map")));
    out.world = std::make_unique<hopnav::Map>(hopnav::build_map_on_grid(options_for("world"), out.map->grid()));
    return out;
  }();
  return m;
}

// The mosaic, or nothing after marking the benchmark skipped with the reason.
const LargeMap* large_map_or_skip(benchmark::State& state) {
  const LargeMap& m = large_map();
  if (!m.map) {
    state.SkipWithError(m.error.c_str());
    return nullptr;
  }
  return &m;
}

double megapixels(const hopnav::Map& map) { return map.width() * static_cast<double>(map.height()) / 1e6; }

// A second-date frame centred on `centre` (map px).
cv::Mat frame_at(const hopnav::Registrar& r, const hopnav::Map& world, int window, cv::Point2d centre) {
  const cv::Point2d tl = r.top_left_of(centre);
  const int side = window + 2 * kFrameMargin;
  return world.grey()(cv::Rect(static_cast<int>(tl.x) - kFrameMargin, static_cast<int>(tl.y) - kFrameMargin, side, side))
      .clone();
}

// Argument 0: the coarse level on a frame 5 px off its prediction.
// Argument 1: an outlier frame (distance threshold 0: no level accepts), so
// the coarse and then the fine level run: the fine level costs the difference.
void BM_LargeMapLocalSearch(benchmark::State& state) {
  const LargeMap* found = large_map_or_skip(state);
  if (!found) return;
  const LargeMap& m = *found;
  cv::setNumThreads(1);
  hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  if (state.range(0) == 1) config.search.distance_threshold = 0.0;
  hopnav::Registrar registrar(*m.map, config);
  const cv::Point2d centre(m.map->width() / 2.0, m.map->height() / 2.0);
  const cv::Mat frame = frame_at(registrar, *m.world, config.hog.window, centre);
  registrar.locate_near(frame, centre + cv::Point2d(5, -5));  // its HOG tile is built here, not timed
  for (auto _ : state) benchmark::DoNotOptimize(registrar.locate_near(frame, centre + cv::Point2d(5, -5)));
  state.counters["map_mpx"] = megapixels(*m.map);
}
BENCHMARK(BM_LargeMapLocalSearch)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// A global search over the whole map from a place on it (its pyramid and
// spectra are built before the clock starts).
void BM_LargeMapGlobalSearch(benchmark::State& state) {
  const LargeMap* found = large_map_or_skip(state);
  if (!found) return;
  const LargeMap& m = *found;
  cv::setNumThreads(1);
  const hopnav::HopConfig config = hopnav::HopConfig::from_preset("hopnav");
  hopnav::Registrar registrar(*m.map, config);
  const cv::Point2d centre(m.map->width() * 0.3, m.map->height() * 0.6);
  const cv::Mat frame = frame_at(registrar, *m.world, config.hog.window, centre);
  registrar.locate_global(frame);
  double error_px = 0.0;
  for (auto _ : state) {
    const hopnav::Registration r = registrar.locate_global(frame);
    error_px = cv::norm(r.centre - centre);
  }
  state.counters["map_mpx"] = megapixels(*m.map);
  state.counters["error_px"] = error_px;
}
BENCHMARK(BM_LargeMapGlobalSearch)->Unit(benchmark::kMillisecond);

}  // namespace
