// hop-bench-ceiling: what the local matcher makes of every frame of a
// dataset when its search square is centred on the truth. The frames are
// rectified as the localiser rectifies them (its motion stage: attitude and
// altitude as measured, the heading and height it has not corrected), so the
// figures are the registration's ceiling for that matcher on that flight: a
// failure the matcher makes at the truth no tracking can avoid. A flight's
// failures against its ceiling say whether to work on the localiser or on
// what it matches (docs/evaluation.md, "The registration ceiling").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "hopnav/cli/args.hpp"
#include "hopnav/config/hop_config.hpp"
#include "hopnav/core/statistics.hpp"
#include "hopnav/core/units.hpp"
#include "hopnav/eval/evaluator.hpp"
#include "hopnav/geo/terrain_io.hpp"
#include "hopnav/localizer/cfog_map_levels.hpp"
#include "hopnav/localizer/localizer.hpp"
#include "hopnav/localizer/matcher.hpp"
#include "hopnav/localizer/matching_geometry.hpp"
#include "hopnav/sim/dataset.hpp"
#include "hopnav/sim/dataset_timeline.hpp"

namespace {

const char* kUsage = R"(usage: hop-bench-ceiling DATASET [options]
  --method M        hop-eval's method whose configuration is used (default hop; hop_dem: with the DEM)
  --config FILE     the configuration (default: the hopnav preset)
  --every N         match every Nth frame (default 1; all frames still pass the motion stage)
  --frames-csv F    one row per frame: window, score, PSR, fixed, refusal, distance to the truth
)";

// Sensor samples reach the motion stage this far past a frame's time, as the
// pipeline's association waits for samples that bracket it.
constexpr std::int64_t kSensorLeadNs = 300000000;
// A fix this far from the truth, map px, counts as a wrong one.
constexpr double kWrongPx = 6.0;
constexpr int kProgressSteps = 10;

struct FrameResult {
  int frame = 0;
  int window = 0;
  hopnav::LocalMatch match;
  double distance_px = -1.0;  // the match from the truth; -1: no window or no peak
  std::string skipped;        // why no match ran
};

int run(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::cout << kUsage;
    return argc < 2 ? 1 : 0;
  }
  const std::string folder = argv[1];
  const hopnav::cli::Args args(argc - 1, argv + 1, {"method", "config", "every", "frames-csv"});
  const std::string method = args.one("method", "hop");
  const int every = static_cast<int>(args.integer("every", 1, 1, 100000));
  const hopnav::Dataset d = hopnav::read_dataset(folder);
  const hopnav::Map map = hopnav::dataset_map(d);
  const hopnav::HopConfig base = args.has("config") ? hopnav::HopConfig::load(args.one("config"))
                                                    : hopnav::HopConfig::from_preset("hopnav");
  const hopnav::HopConfig config = hopnav::method_config(method, d, base);
  hopnav::Localizer localizer(map, config, hopnav::load_map_terrain(config.map, map.grid()));
  hopnav::HopConfig cubed = config;
  cubed.localizer.cfog.map_cache_mb = std::max(1.0, config.localizer.cfog.map_cache_mb);
  const std::vector<hopnav::HogOptions> hogs = hopnav::matching_layouts(config.hog, config.localizer.geometry);
  const auto levels = hopnav::CfogMapLevels::for_layouts(map, cubed.localizer.cfog, hogs);
  std::vector<std::unique_ptr<hopnav::MatcherLayout>> layouts;
  for (const hopnav::HogOptions& hog : hogs) layouts.push_back(hopnav::make_matcher_layout(map, config, hog, levels));

  std::vector<hopnav::PipelineInput> inputs;
  hopnav::replay_dataset(d, [&](hopnav::PipelineInput in) { inputs.push_back(std::move(in)); });
  std::vector<FrameResult> results;
  size_t next_sensor = 0;
  int frame = -1;
  const int frames = static_cast<int>(d.frames.size());
  for (const hopnav::PipelineInput& input : inputs) {
    const auto* image = std::get_if<hopnav::ImageInput>(&input);
    if (!image) continue;
    ++frame;
    for (; next_sensor < inputs.size(); ++next_sensor) {
      const hopnav::PipelineInput& s = inputs[next_sensor];
      if (const auto* a = std::get_if<hopnav::AttitudeInput>(&s)) {
        if (a->t_ns > image->t_ns + kSensorLeadNs) break;
        localizer.feed_attitude(a->t_ns, a->attitude, a->body_rates);
      } else if (const auto* h = std::get_if<hopnav::AltitudeInput>(&s)) {
        if (h->t_ns > image->t_ns + kSensorLeadNs) break;
        localizer.feed_altitude(h->t_ns, h->altitude_m);
      }
    }
    const hopnav::FrameMotion m = localizer.motion(image->t_ns, image->grey);
    if (frames >= kProgressSteps && frame % (frames / kProgressSteps) == 0) {
      std::fprintf(stderr, "hop-bench-ceiling: %d %%\n", 100 * frame / frames);
    }
    if (frame % every != 0) continue;
    FrameResult r;
    r.frame = frame;
    if (m.reject != hopnav::Reason::none) {
      r.skipped = hopnav::name_of(m.reject);
    } else if (!m.can_register) {
      r.skipped = hopnav::name_of(hopnav::Reason::registration_frame_does_not_cover_the_window);
    } else {
      const hopnav::GroundTruthRecord& g = d.groundtruth.at(static_cast<size_t>(frame));
      const cv::Point2d truth(g.map_x_px, g.map_y_px);
      hopnav::MatcherLayout& layout = *layouts.at(static_cast<size_t>(m.layout));
      levels->start_frame();
      r.window = layout.config.hog.window;
      r.match = layout.matcher->match_near(m.rectified, truth + m.window_offset_px);
      const cv::Point2d at = hopnav::vehicle_at(r.match, m.window_offset_px);
      if (std::isfinite(at.x)) r.distance_px = cv::norm(at - truth);
    }
    results.push_back(r);
  }

  // The summary: how many matched windows the matcher fixes at the truth,
  // where its best place lies, and why it refused the rest.
  int matched = 0, fixed = 0, wrong = 0, within3 = 0, within6 = 0;
  std::vector<double> scores;
  std::map<std::string, int> refused, skipped;
  for (const FrameResult& r : results) {
    if (!r.skipped.empty()) {
      ++skipped[r.skipped];
      continue;
    }
    ++matched;
    scores.push_back(1.0 - r.match.md);
    within3 += r.distance_px >= 0.0 && r.distance_px <= 3.0;
    within6 += r.distance_px >= 0.0 && r.distance_px <= kWrongPx;
    if (r.match.fixed) {
      ++fixed;
      wrong += r.distance_px < 0.0 || r.distance_px > kWrongPx;
    } else {
      ++refused[hopnav::name_of(r.match.refused)];
    }
  }
  const auto share = [&](int n) { return matched > 0 ? 100.0 * n / matched : 0.0; };
  std::printf("%s (%s, %s matcher): %zu frames looked at, %d matched\n", folder.c_str(), method.c_str(),
              config.localizer.matcher.c_str(), results.size(), matched);
  std::printf("fixed at the truth %.1f %% (of them > %.0f px off: %d); best place within 3 px %.1f %%, within %.0f px "
              "%.1f %%\n",
              share(fixed), kWrongPx, wrong, share(within3), kWrongPx, share(within6));
  std::printf("score (1 - md) p25 / median / p75: %.3f / %.3f / %.3f\n", hopnav::percentile(scores, 25.0),
              hopnav::percentile(scores, 50.0), hopnav::percentile(scores, 75.0));
  for (const auto& [reason, n] : refused) std::printf("refused %d (%s)\n", n, reason.c_str());
  for (const auto& [reason, n] : skipped) std::printf("not matched %d (%s)\n", n, reason.c_str());

  if (args.has("frames-csv")) {
    std::ofstream csv(args.one("frames-csv"));
    csv << "frame,window_px,score,psr,fixed,refused,distance_px,skipped\n";
    for (const FrameResult& r : results) {
      csv << r.frame << ',' << r.window << ',' << (r.skipped.empty() ? 1.0 - r.match.md : -1.0) << ','
          << r.match.psr << ',' << (r.match.fixed ? 1 : 0) << ',' << hopnav::name_of(r.match.refused) << ','
          << r.distance_px << ',' << r.skipped << '\n';
    }
    std::printf("frames: %s\n", args.one("frames-csv").c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hop-bench-ceiling", argc, argv, run); }
