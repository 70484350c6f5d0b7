// hop-sim: renders a flight over real imagery into a dataset folder.
#include <cstdint>
#include <cstdio>
#include <iostream>

#include "hopnav/cli/args.hpp"
#include "hopnav/sim/simulator.hpp"

namespace {

const char* kUsage = R"(usage: hop-sim SCENARIO.json OUT_DIR [--seed N]

Renders the scenario's flight (../shared/docs/evaluation.md) into OUT_DIR:
meta.json, cam0/ (frames), imu0/, alt0/, groundtruth/. Standard scenarios are
in config/scenarios/. Same scenario and seed, same dataset. --seed draws the
same flight's noise anew (another draw of every random error source) instead
of the scenario's own seed.
)";

int run(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--help") {
    std::cout << kUsage;
    return 0;
  }
  if (argc < 3) {
    std::cerr << kUsage;
    return 1;
  }
  const hopnav::cli::Args args(argc - 2, argv + 2, {"seed"});
  hopnav::Scenario scenario = hopnav::Scenario::load(argv[1]);
  if (args.has("seed")) scenario.seed = static_cast<unsigned>(args.integer("seed", scenario.seed, 0, UINT32_MAX));
  std::fprintf(stderr, "hop-sim: scenario '%s', seed %u -> %s\n", scenario.name.c_str(), scenario.seed, argv[2]);
  int last_percent = -1;
  const auto summary = hopnav::simulate(scenario, argv[2], [&](int done, int total) {
    const int percent = 100 * done / total;
    if (percent / 10 != last_percent / 10 || done == total) {
      std::fprintf(stderr, "hop-sim: %d / %d frames (%d %%)\n", done, total, percent);
      last_percent = percent;
    }
  });
  std::printf("frames: %d\nduration: %.1f s\npath length: %.1f m\nmean altitude: %.1f m\n"
              "footprint: %.1f x %.1f m\nplacement: %s\n",
              summary.frames, summary.duration_s, summary.path_length_m, summary.mean_altitude_m,
              summary.footprint_width_m, summary.footprint_height_m, summary.placement.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hop-sim", argc, argv, run); }
