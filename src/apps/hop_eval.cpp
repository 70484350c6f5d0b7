// hop-eval: runs every method on one dataset and reports them side by side.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <opencv2/core/utility.hpp>
#include <sstream>

#include "hopnav/cli/args.hpp"
#include "hopnav/eval/evaluator.hpp"
#include "hopnav/eval/plots.hpp"
#include "hopnav/localizer/reasons.hpp"

namespace {

const char* kUsage = R"(usage: hop-eval DATASET [--methods hop,hop_no_of,of_only,ncc,gncc,orb,sift] [--config FILE | --preset P]
                [--window PX] [--json REPORT] [--plots DIR] [--frames-csv FILE]

Runs each method over the dataset folder (made by hop-sim) in one process, on
one thread, and prints a table of horizontal errors against ground truth
(after the first fix), registration failures, wrong fixes and time per frame.
--frames-csv writes one row per method and frame (state, level, window, MD,
PSR, error, the local search's best place and why it was refused) for reading
the failures behind a figure.
)";

int run(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::cout << kUsage;
    return argc < 2 ? 1 : 0;
  }
  const hopnav::cli::Args args(argc - 1, argv + 1, {"methods", "config", "json", "plots", "window", "preset", "frames-csv"});
  const std::string root = hopnav::source_dir();
  hopnav::HopConfig config = args.has("preset") ? hopnav::HopConfig::from_preset(args.one("preset"))
                                                : hopnav::HopConfig::load(args.one("config", root + "/config/default.json"));
  if (args.has("window")) {
    // One fixed window instead of the per-frame choice; it must fit in the
    // frame's footprint at the flight's altitude.
    config.hog.window = static_cast<int>(args.integer("window", config.hog.window, 1, 100000));
    config.hog.validate();
    config.localizer.geometry.windows.clear();
  }
  const std::vector<std::string> methods = args.list("methods", "hop,hop_no_of,of_only,ncc", hopnav::method_names());

  // One thread, as documented: OpenCV would otherwise split its loops over
  // both cores, which times the machine rather than the method.
  cv::setNumThreads(1);
  const hopnav::Dataset d = hopnav::read_dataset(argv[1]);
  const hopnav::Map map = hopnav::dataset_map(d);
  std::fprintf(stderr, "hop-eval: %s, %zu frames, map %d x %d at %.3g px/m\n", d.meta.value("name", "").c_str(),
               d.frames.size(), map.width(), map.height(), map.px_per_m());
  std::vector<hopnav::MethodReport> reports;
  for (const auto& m : methods) {
    int last = -1;
    reports.push_back(hopnav::run_method(m, d, map, config, [&](const std::string& name, int done, int total) {
      const int percent = 100 * done / total;
      if (percent / 10 != last / 10) std::fprintf(stderr, "hop-eval: %s %d %%\n", name.c_str(), percent), last = percent;
    }));
  }

  // Ratios to hop when it ran: what a user weighs when choosing a method.
  const hopnav::MethodReport* hop = nullptr;
  for (const auto& r : reports) {
    if (r.name == "hop") hop = &r;
  }
  std::printf("\n%-10s %9s %9s %9s %9s %9s %9s %9s %9s %8s", "method", "rmse m", "mean m", "p95 m", "max m",
              "failures", "wrong", "ms med", "ms p99", "Hz");
  if (hop) std::printf(" %9s %9s", "rmse/hop", "ms/hop");
  std::printf("\n");
  nlohmann::json report = {{"dataset", d.meta.value("name", "")}, {"frames", d.frames.size()},
                           {"config", config.to_json()}};
  for (const auto& r : reports) {
    std::printf("%-10s %9.2f %9.2f %9.2f %9.2f %8.1f%% %8.1f%% %9.2f %9.2f %8.0f", r.name.c_str(), r.rmse_m,
                r.mean_m, r.p95_m, r.max_m, 100 * r.failure_rate, 100 * r.wrong_fix_rate, r.ms_median, r.ms_p99,
                r.hz);
    if (hop) std::printf(" %9.2f %9.2f", r.rmse_m / hop->rmse_m, r.ms_median / hop->ms_median);
    std::printf("\n");
    report["methods"][r.name] = r.to_json();
  }
  std::printf("\nfirst fix (nothing is scored before it):");
  for (const auto& r : reports) {
    if (r.first_fix_frame < 0) {
      std::printf("  %s NONE in %zu frames: nothing scored, every frame a failure;", r.name.c_str(), d.frames.size());
    } else {
      std::printf("  %s frame %d (%.1f s);", r.name.c_str(), r.first_fix_frame, r.first_fix_s);
    }
  }
  std::printf("\n");
  std::printf("\ndrift (RMSE over the true path flown; end: the last frame's error; steep: frames over relief "
              "above %.0f %% of the height):\n", 100 * hopnav::MethodReport::kSteepReliefShare);
  for (const auto& r : reports) {
    std::printf("%-10s path %8.1f m  drift %6.2f %%  end %8.2f m", r.name.c_str(), r.path_length_m, r.drift_percent,
                r.end_error_m);
    if (r.steep_frames > 0) std::printf("  steep %d frames, rmse %.2f m", r.steep_frames, r.rmse_steep_m);
    std::printf("\n");
  }
  std::printf("\nper stage (median ms; global: mean per frame; cpu: the frame's CPU time, median): ");
  for (const auto& r : reports) {
    std::printf("%s rectify %.2f flow %.2f search %.2f global %.2f cpu %.2f; ", r.name.c_str(), r.rectify_ms, r.flow_ms,
                r.search_ms, r.global_ms_mean, r.cpu_ms_median);
  }
  std::printf("\n\ncovariance (errors inside the 1-sigma / 95 %% ellipse, NEES mean / median; "
              "a true 2-D Gaussian: 39 %%, 95 %%, 2 / 1.4):\n");
  for (const auto& r : reports) {
    const auto row = [](const char* what, const hopnav::CovarianceConsistency& c) {
      std::printf("  %-10s %4d  %5.1f%% %5.1f%%  %7.2f %6.2f", what, c.estimates, 100 * c.within_1sigma,
                  100 * c.within_95, c.nees_mean, c.nees_median);
    };
    std::printf("%-10s", r.name.c_str());
    row("all", r.covariance);
    row("registered", r.covariance_registered);
    row("predicted", r.covariance_predicted);
    std::printf("\n");
  }
  for (const auto& r : reports) {
    std::printf("%s: frames per window (px):", r.name.c_str());
    for (const auto& [side, n] : r.windows) std::printf(" %d: %d", side, n);
    std::printf("\n");
    // Refusals first, then the events counted beside them (heights corrected,
    // peaks vouched for), which refused nothing.
    for (const bool notes : {false, true}) {
      for (const auto& [reason, count] : r.rejected) {
        if (hopnav::is_note(reason) != notes) continue;
        std::printf("%s: %s %d (%s)\n", r.name.c_str(), notes ? "counted" : "rejected", count, reason.c_str());
      }
    }
  }
  if (args.has("json")) {
    std::ofstream(args.one("json")) << report.dump(2) << "\n";
    std::printf("report: %s\n", args.one("json").c_str());
  }
  if (args.has("frames-csv")) {
    std::ofstream csv(args.one("frames-csv"));
    csv << "method,frame,t_s,accepted,reason,state,level,window_px,md,psr,sigma_m,cov_ee,cov_en,cov_nn,error_m,truth_x,truth_y,x,y,match_x,match_y,match_refused\n";
    for (const auto& r : reports) {
      for (size_t k = 0; k < r.frames.size(); ++k) {
        const hopnav::FrameOutcome& f = r.frames[k];
        const hopnav::Estimate& e = f.estimate;
        csv << r.name << ',' << k << ',' << e.t_ns * 1e-9 << ',' << e.accepted << ',' << hopnav::name_of(e.reason)
            << ',' << hopnav::to_string(e.state) << ',' << hopnav::to_string(e.level) << ',' << e.window_px << ','
            << e.md << ',' << e.psr << ',' << e.sigma_m() << ',' << e.covariance_en_m2(0, 0) << ','
            << e.covariance_en_m2(0, 1) << ',' << e.covariance_en_m2(1, 1) << ',' << (e.has_position ? f.error_m : -1.0) << ','
            << f.truth_px.x << ',' << f.truth_px.y << ',' << e.map_px.x << ',' << e.map_px.y << ',' << e.match_px.x << ','
            << e.match_px.y << ',' << hopnav::name_of(e.match_refused) << '\n';
      }
    }
    std::printf("frames: %s\n", args.one("frames-csv").c_str());
  }
  if (args.has("plots")) {
    for (const auto& file : hopnav::write_plots(map, reports, args.one("plots"))) std::printf("plot: %s\n", file.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hop-eval", argc, argv, run); }
