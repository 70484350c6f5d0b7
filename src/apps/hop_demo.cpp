// hop-demo: the offline registration demo on the embedded two-date data.
// Frames are cut from the second date on the map's grid at random places and
// registered on the first date, globally and locally from a perturbed
// prediction; errors against the true place are printed, summarised and drawn.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "hopnav/cli/args.hpp"
#include "hopnav/config/hop_config.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/search/registrar.hpp"
#include "hopnav/core/statistics.hpp"

namespace {

const char* kUsage = R"(usage: hop-demo [options]

  --config FILE     options (default: config/default.json of the repository)
  --world RASTER... imagery the frames are cut from (default: the demo's second date)
  --frames N        number of frames (default 40)
  --shift PX        largest error of the local search's prediction, per axis (default 15)
  --seed N          frame placement (default 1)
  --out DIR         where the picture and the JSON summary go (default hop-demo-out)
  --help
)";

// A frame carries this many pixels around its window, as a real crop would.
constexpr int kFrameMargin = 8;
// A registration within this many map pixels of the truth counts as correct.
constexpr double kCorrectPx = 3.0;

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

struct Trial {
  cv::Point2d truth;
  hopnav::Registration global;
  hopnav::Registration local;
  double global_error_px = 0, local_error_px = 0, global_ms = 0, local_ms = 0;
};

void draw(const hopnav::Map& map, const std::vector<Trial>& trials, int window,
          const std::string& file) {
  cv::Mat canvas;
  cv::cvtColor(map.grey(), canvas, cv::COLOR_GRAY2BGR);
  const cv::Scalar truth(0, 200, 0), fixed(255, 128, 0), outlier(0, 0, 255), global(0, 220, 255);
  for (const auto& t : trials) {
    const cv::Point2d half(window / 2.0, window / 2.0);
    cv::rectangle(canvas, cv::Rect(t.truth - half, cv::Size(window, window)), truth, 1);
    cv::drawMarker(canvas, t.global.centre, global, cv::MARKER_DIAMOND, 10, 2);
    cv::drawMarker(canvas, t.local.centre, t.local.fixed ? fixed : outlier, cv::MARKER_CROSS, 12, 2);
    cv::circle(canvas, t.truth, 3, truth, cv::FILLED);
  }
  cv::rectangle(canvas, cv::Rect(0, 0, 290, 78), cv::Scalar(0, 0, 0), cv::FILLED);
  int y = 18;
  for (auto [label, colour] : {std::pair{"truth: frame footprint and centre", truth},
                               std::pair{"local search fix", fixed},
                               std::pair{"local search outlier", outlier},
                               std::pair{"global search", global}}) {
    cv::putText(canvas, label, {8, y}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
    y += 18;
  }
  cv::imwrite(file, canvas);
}

int run(int argc, char** argv) {
  const hopnav::cli::Args args(argc, argv, {"config", "world", "frames", "shift", "seed", "out", "help"});
  if (args.has("help")) {
    std::cout << kUsage;
    return 0;
  }
  const std::string root = hopnav::source_dir();
  const hopnav::HopConfig config =
      hopnav::HopConfig::load(args.one("config", root + "/config/default.json"));
  hopnav::MapOptions world_options = config.map;
  world_options.rasters = args.has("world") ? args.all("world")
                                            : std::vector<std::string>{root + "/data/demo/s2_tgt_2016-05-29.tif"};
  const int frames = static_cast<int>(args.integer("frames", 40, 1, 100000));
  const double shift = args.number("shift", 15, 0, 1000);
  const auto seed = static_cast<unsigned>(args.integer("seed", 1, 0, UINT32_MAX));
  const std::string out_dir = args.one("out", "hop-demo-out");
  if (frames < 1 || shift < 0) throw hopnav::Error("--frames must be >= 1 and --shift >= 0");

  std::cout << "config: " << config.to_json().dump() << "\n";
  auto t0 = std::chrono::steady_clock::now();
  const hopnav::Map map = hopnav::build_map(config.map);
  const hopnav::Map world = hopnav::build_map_on_grid(world_options, map.grid());
  std::printf("map: %d x %d px at %.4g px/m (%.0f x %.0f m), centre %.6f, %.6f; world on the same grid; %.0f ms\n",
              map.width(), map.height(), map.px_per_m(), map.width() / map.px_per_m(),
              map.height() / map.px_per_m(), map.grid().centre.lat, map.grid().centre.lon, elapsed_ms(t0));
  hopnav::Registrar registrar(map, config);
  // Tiles are built on demand; build the first now so its cost is reported on
  // its own (for a map of one tile, that is the whole table).
  registrar.table().table_for_window(registrar.table().min_x(), registrar.table().min_y());
  std::printf("HOG lookup table: %.2f s, %.1f MiB\n", registrar.table().build_seconds(),
              registrar.table().memory_bytes() / 1048576.0);

  const int window = config.hog.window;
  const int frame_side = window + 2 * kFrameMargin;
  const cv::Mat both_valid = map.valid() & world.valid();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> pick_x(0, map.width() - frame_side);
  std::uniform_int_distribution<int> pick_y(0, map.height() - frame_side);
  std::uniform_real_distribution<double> pick_shift(-shift, shift);

  std::vector<Trial> trials;
  std::printf("\n%5s %18s | %-8s %8s %6s | %-8s %-7s %8s %6s %6s\n", "frame", "truth (px)", "global",
              "err m", "ms", "local", "level", "err m", "MD", "PSR");
  for (int attempt = 0; static_cast<int>(trials.size()) < frames && attempt < frames * 100; ++attempt) {
    const cv::Rect crop(pick_x(rng), pick_y(rng), frame_side, frame_side);
    if (cv::countNonZero(both_valid(crop)) != crop.area()) continue;  // off the data
    const cv::Mat frame = world.grey()(crop).clone();
    Trial t;
    t.truth = {crop.x + kFrameMargin + (window - 1) / 2.0, crop.y + kFrameMargin + (window - 1) / 2.0};
    auto start = std::chrono::steady_clock::now();
    t.global = registrar.locate_global(frame);
    t.global_ms = elapsed_ms(start);
    const cv::Point2d predicted = t.truth + cv::Point2d(pick_shift(rng), pick_shift(rng));
    start = std::chrono::steady_clock::now();
    t.local = registrar.locate_near(frame, predicted);
    t.local_ms = elapsed_ms(start);
    t.global_error_px = cv::norm(t.global.centre - t.truth);
    t.local_error_px = cv::norm(t.local.centre - t.truth);
    trials.push_back(t);
    std::printf("%5zu %8.1f,%8.1f | %-8s %8.1f %6.1f | %-8s %-7s %8.1f %6.3f %6.2f\n", trials.size(),
                t.truth.x, t.truth.y, t.global.fixed ? "fixed" : "outlier",
                t.global_error_px / map.px_per_m(), t.global_ms, t.local.fixed ? "fixed" : "outlier",
                hopnav::to_string(t.local.level).c_str(), t.local_error_px / map.px_per_m(),
                t.local.md, t.local.psr);
  }
  if (trials.empty()) throw hopnav::Error("no place where map and world both have data");

  std::vector<double> ge, le, gms, lms;
  cv::Point2d mean_offset_m;  // a shared offset is georeference, not noise
  int global_ok = 0, local_fixed = 0, local_ok = 0;
  for (const auto& t : trials) {
    ge.push_back(t.global_error_px / map.px_per_m());
    le.push_back(t.local_error_px / map.px_per_m());
    gms.push_back(t.global_ms);
    lms.push_back(t.local_ms);
    global_ok += t.global_error_px <= kCorrectPx;
    local_fixed += t.local.fixed;
    local_ok += t.local.fixed && t.local_error_px <= kCorrectPx;
    mean_offset_m += (t.global.centre - t.truth) / (map.px_per_m() * static_cast<double>(trials.size()));
  }
  const double n = static_cast<double>(trials.size());
  std::printf("\nsummary over %zu frames (second date on the first date's map, %d px window = %.0f m):\n",
              trials.size(), window, window / map.px_per_m());
  std::printf("  global search: %.0f %% within %.0f px, median error %.1f m, median %.0f ms/frame\n",
              100.0 * global_ok / n, kCorrectPx, hopnav::median(ge), hopnav::median(gms));
  std::printf("  local search:  %.0f %% fixed, %.0f %% fixed within %.0f px, median error %.1f m, median %.2f ms/frame\n",
              100.0 * local_fixed / n, 100.0 * local_ok / n, kCorrectPx, hopnav::median(le), hopnav::median(lms));

  std::printf("  mean global offset: %.1f m east, %.1f m north (an offset shared by all frames is a\n"
              "  georeference shift between the dates, not a registration error)\n",
              mean_offset_m.x, -mean_offset_m.y);

  std::filesystem::create_directories(out_dir);
  const std::string picture = out_dir + "/registration.png";
  draw(map, trials, window, picture);
  nlohmann::json summary = {{"frames", trials.size()},
                            {"global_within_3px", global_ok / n},
                            {"global_median_error_m", hopnav::median(ge)},
                            {"local_fixed_rate", local_fixed / n},
                            {"local_fixed_within_3px", local_ok / n},
                            {"local_median_error_m", hopnav::median(le)},
                            {"global_ms_median", hopnav::median(gms)},
                            {"mean_offset_east_m", mean_offset_m.x},
                            {"mean_offset_north_m", -mean_offset_m.y},
                            {"local_ms_median", hopnav::median(lms)},
                            {"config", config.to_json()}};
  std::ofstream(out_dir + "/summary.json") << summary.dump(2) << "\n";
  std::printf("  picture: %s, summary: %s/summary.json\n", picture.c_str(), out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hop-demo", argc, argv, run); }
