// hop-bench-scale: what a map's size costs — memory at peak, time to the first
// fix (load + global search) and per-frame registration time along a long
// path. One map per run (peak memory is per process); scripts/bench-scale.sh
// runs the sizes and makes the table.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "hopnav/cli/args.hpp"
#include "hopnav/config/hop_config.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/core/statistics.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/search/registrar.hpp"

namespace {

const char* kUsage = R"(usage: hop-bench-scale --dir DIR [--frames 3000] [--step-px 3] [--rate-hz 0] [--config FILE]
                       [--px-per-m 3.15] [--global-trials 20] [--json OUT.json]

DIR is from hop-make-large-map (map.tif, world.tif and their .hopmap caches).
Loads the map, finds the first frame by global search over the whole map,
then registers FRAMES second-date crops along a lawnmower path (rows 400 px
apart joined by legs, STEP_PX per frame, 300 px from the edges), each predicted from the last
fix plus the true step plus 2 px of noise, as optical flow would, RATE_HZ
frames a second (0: back to back; a camera's rate lets the second thread
build HOG tiles ahead of the path, as in flight); then runs
GLOBAL_TRIALS whole-map searches from random places. Prints peak resident
memory, load and first-fix times, per-frame median / p99 / max, the accuracy
and the global search's hit rate, and with --json writes them.
)";

constexpr int kFrameMargin = 8;          // pixels around the window, as a real crop has
constexpr double kPredictionNoisePx = 2.0;
constexpr int kRowSpacingPx = 400;
constexpr int kEdgePx = 300;
constexpr double kFixedWithinPx = 5.0;   // "correct" for a second-date fix

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // kB on Linux
}

double current_rss_mib() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * 4096.0 / (1024.0 * 1024.0);
}

// Window centres along the path, one per frame: east-west rows joined by
// north-south legs, every move STEP px (no jumps: a flight has none).
std::vector<cv::Point> lawnmower(cv::Size map, int frames, int step) {
  std::vector<cv::Point> out;
  const int x0 = kEdgePx, x1 = map.width - kEdgePx, y0 = kEdgePx, y1 = map.height - kEdgePx;
  if (x1 <= x0 || y1 <= y0) throw hopnav::Error("bench: the map is too small for the path");
  cv::Point p(x0, y0);
  int dir = 1, dy = 1, leg = 0;  // leg > 0: px still to go south (or north)
  while (static_cast<int>(out.size()) < frames) {
    out.push_back(p);
    if (leg > 0) {
      p.y += dy * std::min(step, leg);
      leg -= step;
      continue;
    }
    p.x += dir * step;
    if (p.x > x1 || p.x < x0) {  // end of a row: turn and fly to the next
      p.x = std::clamp(p.x, x0, x1);
      dir = -dir;
      if (p.y + dy * kRowSpacingPx > y1 || p.y + dy * kRowSpacingPx < y0) dy = -dy;
      leg = kRowSpacingPx;
    }
  }
  return out;
}

int run(int argc, char** argv) {
  const hopnav::cli::Args args(argc, argv, {"dir", "frames", "step-px", "rate-hz", "config", "px-per-m", "json", "global-trials", "help"});
  if (args.has("help") || !args.has("dir")) {
    std::cout << kUsage;
    return args.has("help") ? 0 : 1;
  }
  const std::filesystem::path dir = args.one("dir");
  const int frames = static_cast<int>(args.number("frames", 3000));
  const int step = static_cast<int>(args.number("step-px", 3));
  hopnav::HopConfig config = args.has("config") ? hopnav::HopConfig::load(args.one("config"))
                                                : hopnav::HopConfig::from_preset("hopnav");
  auto options_for = [&](const char* name) {
    hopnav::MapOptions o = config.map;
    o.rasters = {(dir / (std::string(name) + ".tif")).string()};
    o.px_per_m = args.number("px-per-m", 3.15);
    o.cache_file = (dir / (std::string(name) + ".hopmap")).string();
    return o;
  };
  config.map = options_for("map");
  const auto t0 = std::chrono::steady_clock::now();
  auto since = [](auto t) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count(); };

  const hopnav::Map map = hopnav::build_map(config.map);
  const double load_s = since(t0);
  const hopnav::Map world = hopnav::build_map_on_grid(options_for("world"), map.grid());  // from its cache when it matches
  if (!(world.grid() == map.grid())) throw hopnav::Error("bench: world and map grids differ");
  const double mpx = map.width() * static_cast<double>(map.height()) / 1e6;
  std::fprintf(stderr, "hop-bench-scale: %d x %d px (%.1f Mpx) loaded in %.3f s\n", map.width(), map.height(), mpx, load_s);

  // The first fix's clock starts here: a small map's registrar builds its
  // one HOG tile when made, a large map's the tile the search lands in.
  const auto g0 = std::chrono::steady_clock::now();
  hopnav::Registrar registrar(map, config);
  const int window = config.hog.window, side = window + 2 * kFrameMargin;
  auto frame_at = [&](cv::Point centre) {
    const cv::Point tl = cv::Point(static_cast<int>(registrar.top_left_of(centre).x),
                                   static_cast<int>(registrar.top_left_of(centre).y)) -
                         cv::Point(kFrameMargin, kFrameMargin);
    return world.grey()(cv::Rect(tl, cv::Size(side, side))).clone();
  };
  const std::vector<cv::Point> path = lawnmower(cv::Size(map.width(), map.height()), frames, step);
  auto truth_of = [&](cv::Point c) {
    return registrar.centre_of(registrar.top_left_of(c));  // the same point, as the registrar rounds it
  };

  // First fix: global search over the whole map (its pyramid is built here).
  const hopnav::Registration first = registrar.locate_global(frame_at(path.front()));
  const double global_s = since(g0);
  const double first_error = cv::norm(first.centre - truth_of(path.front()));
  std::fprintf(stderr, "hop-bench-scale: first fix %s in %.3f s (error %.1f px, md %.3f)\n",
               first.fixed ? "accepted" : "rejected", global_s, first_error, first.md);

  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, kPredictionNoisePx);
  std::vector<double> ms, errors;
  int fixed = 0, correct = 0;
  cv::Point2d estimate = truth_of(path.front());  // tracking starts from the truth: the first fix is judged above
  const double rate_hz = args.number("rate-hz", 0.0);
  const auto track_start = std::chrono::steady_clock::now();
  for (size_t i = 1; i < path.size(); ++i) {
    if (rate_hz > 0.0) std::this_thread::sleep_until(track_start + std::chrono::duration<double>(i / rate_hz));
    const cv::Point2d truth = truth_of(path[i]);
    const cv::Point2d predicted = estimate + (truth - truth_of(path[i - 1])) + cv::Point2d(noise(rng), noise(rng));
    const cv::Mat frame = frame_at(path[i]);
    const auto f0 = std::chrono::steady_clock::now();
    const hopnav::Registration r = registrar.locate_near(frame, predicted);
    ms.push_back(1000.0 * since(f0));
    estimate = r.fixed ? r.centre : predicted;
    const double e = cv::norm(estimate - truth);
    errors.push_back(e);
    fixed += r.fixed;
    correct += r.fixed && e <= kFixedWithinPx;
    if (i % 500 == 0) std::fprintf(stderr, "hop-bench-scale: %zu / %zu frames\n", i, path.size() - 1);
  }
  double sum2 = 0.0;
  for (double e : errors) sum2 += e * e;

  // Global search over the whole map from frames spread over it (after the
  // tracking, so its peak memory is in the figure above either way).
  std::vector<double> global_ms;
  int global_hits = 0;
  const int global_trials = static_cast<int>(args.number("global-trials", 20));
  std::uniform_int_distribution<int> pick_x(kEdgePx, map.width() - kEdgePx), pick_y(kEdgePx, map.height() - kEdgePx);
  for (int i = 0; i < global_trials; ++i) {
    const cv::Point c(pick_x(rng), pick_y(rng));
    const auto q0 = std::chrono::steady_clock::now();
    const hopnav::Registration g = registrar.locate_global(frame_at(c));
    global_ms.push_back(1000.0 * since(q0));
    global_hits += g.fixed && cv::norm(g.centre - truth_of(c)) <= kFixedWithinPx;
  }
  const auto& cache = registrar.table();
  nlohmann::json out = {
      {"megapixels", mpx}, {"width", map.width()}, {"height", map.height()},
      {"load_s", load_s}, {"global_s", global_s}, {"first_fix_s", load_s + global_s},
      {"first_fix_accepted", first.fixed}, {"first_fix_error_px", first_error},
      {"frames", ms.size()}, {"frame_ms_median", hopnav::percentile(ms, 50.0)},
      {"frame_ms_p99", hopnav::percentile(ms, 99.0)}, {"frame_ms_max", *std::max_element(ms.begin(), ms.end())}, {"rmse_px", std::sqrt(sum2 / errors.size())},
      {"fixed", static_cast<double>(fixed) / ms.size()}, {"correct", static_cast<double>(correct) / ms.size()},
      {"hog_tiles_built", cache.tiles_built()}, {"hog_tiles_evicted", cache.tiles_evicted()},
      {"hog_tiles_prefetched", cache.tiles_prefetched()}, {"hog_waits", cache.waits()},
      {"global_trials", global_trials}, {"global_within_5px", global_hits}, {"global_ms_median", hopnav::percentile(global_ms, 50.0)},
      {"hog_resident_mib", cache.memory_bytes() / 1048576.0}, {"hog_build_s", cache.build_seconds()},
      {"peak_rss_mib", peak_rss_mib()}, {"rss_end_mib", current_rss_mib()},
      {"rate_hz", rate_hz}, {"step_px", step}};
  std::printf("%s\n", out.dump().c_str());
  if (args.has("json")) std::ofstream(args.one("json")) << out.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hop-bench-scale", argc, argv, run); }
