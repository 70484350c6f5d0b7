// Prints the accuracy of registering crops of one raster set (world) on a map
// of another (or the same), and how well MD and PSR separate right from wrong
// matches. A measuring program, not a test: it asserts nothing.
#include <cstdio>
#include <iostream>

#include "hopnav/cli/args.hpp"
#include "hopnav/config/hop_config.hpp"
#include "hopnav/eval/crop_trials.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "hopnav/core/statistics.hpp"

namespace {
// The two dates of a pair are displaced against each other by a smooth field
// (LEVIR 1-9 px, Sentinel-2 ~2 px, Puerto Rico 17 px): fitted per pair as an
// affine map of the window centre, on the matches within kFitPx of the
// georeference, trimmed of those farther than kTrimPx from the fit, so that
// errors can also be read against the pair's own displacement.
constexpr double kFitPx = 10.0;
constexpr double kTrimPx = 2.0;
constexpr int kFitRounds = 3;

struct DisplacementFit {
  std::vector<double> residual_px;   // each crop's error after the field
  std::vector<cv::Point2d> field_px;  // the field at each crop's truth
};

DisplacementFit errors_after_displacement(const std::vector<hopnav::CropTrial>& trials) {
  std::vector<bool> use(trials.size());
  for (size_t i = 0; i < trials.size(); ++i) use[i] = trials[i].error_px <= kFitPx;
  cv::Mat coeffs;  // 3 x 2: offset = [x y 1] * coeffs
  for (int round = 0; round < kFitRounds; ++round) {
    cv::Mat a(0, 3, CV_64F), b(0, 2, CV_64F);
    for (size_t i = 0; i < trials.size(); ++i) {
      if (!use[i]) continue;
      const auto& t = trials[i];
      const cv::Point2d d = t.result.centre - t.truth;
      a.push_back(cv::Mat(cv::Matx13d(t.truth.x, t.truth.y, 1.0)));
      b.push_back(cv::Mat(cv::Matx12d(d.x, d.y)));
    }
    if (a.rows < 6) return {};
    cv::solve(a, b, coeffs, cv::DECOMP_SVD);
    for (size_t i = 0; i < trials.size(); ++i) {
      const auto& t = trials[i];
      const cv::Mat f = cv::Mat(cv::Matx13d(t.truth.x, t.truth.y, 1.0)) * coeffs;
      const cv::Point2d d = t.result.centre - t.truth - cv::Point2d(f.at<double>(0), f.at<double>(1));
      use[i] = t.error_px <= kFitPx && cv::norm(d) <= kTrimPx;
    }
  }
  DisplacementFit out;
  for (const auto& t : trials) {
    const cv::Mat f = cv::Mat(cv::Matx13d(t.truth.x, t.truth.y, 1.0)) * coeffs;
    const cv::Point2d field(f.at<double>(0), f.at<double>(1));
    out.field_px.push_back(field);
    out.residual_px.push_back(cv::norm(t.result.centre - t.truth - field));
  }
  return out;
}

double share_within(const std::vector<double>& errors, double px) {
  if (errors.empty()) return 0.0;
  size_t n = 0;
  for (double e : errors) n += e <= px;
  return static_cast<double>(n) / static_cast<double>(errors.size());
}

const char* kUsage = R"(usage: hop-bench-accuracy --map RASTER... [--world RASTER...] [options]
  --px-per-m K        grid (default: finest input)
  --preset NAME       paper | hopnav (default hopnav), or --config FILE
  --cell N            HOG cell N, block 2N, stride N
  --refine MODE       none | subpixel
  --particles N       coarse particles N
  --tau D             distance threshold tau_d
  --count N           crops (default 200)   --shift PX   prediction error (default 15)
  --min-texture T     skip crops with mean gradient below T (default 0)
  --global            also measure the whole-map search
  --blur SIGMA        global search pre-smoothing
  --signal S          global search signal (grey | gradient | orientation | orientation2)
  --matcher M         local matcher: hop (HOG particle search, default) | cfog | ncc | gradient_ncc
  --window PX         window side (cells scale with it: 12 across; --cell after it)
  --min-psr P         cfog: the PSR a match needs    --min-score S   cfog: the score it needs
  --halved-min-score S  cfog: the score a match on a halved level needs (cfog.halved_min_score)
)";

int run(int argc, char** argv) {
  const hopnav::cli::Args args(argc, argv, {"map", "world", "px-per-m", "preset", "config", "cell",
                                            "refine", "count", "shift", "min-texture", "global",
                                            "signal", "seed", "particles", "tau", "blur", "verbose", "help",
                                            "matcher", "window", "min-psr", "min-score", "halved-min-score"});
  if (args.has("help") || !args.has("map")) {
    std::cout << kUsage;
    return args.has("help") ? 0 : 1;
  }
  hopnav::HopConfig c = args.has("config") ? hopnav::HopConfig::load(args.one("config"))
                                           : hopnav::HopConfig::from_preset(args.one("preset", "hopnav"));
  c.map.rasters = args.all("map");
  c.map.px_per_m = args.number("px-per-m", c.map.px_per_m);
  if (args.has("window")) {
    c.hog.window = args.integer("window", c.hog.window, 24, 4096);
    c.hog.cell = c.hog.window / 12;
    c.hog.block = 2 * c.hog.cell;
    c.hog.stride = c.hog.cell;
    c.hog.validate();
  }
  if (args.has("cell")) {
    c.hog.cell = static_cast<int>(args.number("cell", 32));
    c.hog.block = 2 * c.hog.cell;
    c.hog.stride = c.hog.cell;
    c.hog.validate();
  }
  c.localizer.matcher = args.one("matcher", "hop");
  c.localizer.cfog.min_psr = args.number("min-psr", c.localizer.cfog.min_psr);
  c.localizer.cfog.min_score = args.number("min-score", c.localizer.cfog.min_score);
  c.localizer.cfog.halved_min_score = args.number("halved-min-score", c.localizer.cfog.halved_min_score);
  c.search.refine = args.one("refine", c.search.refine);
  c.search.particles = static_cast<int>(args.number("particles", c.search.particles));
  c.search.distance_threshold = args.number("tau", c.search.distance_threshold);
  c.global.signal = args.one("signal", c.global.signal);
  c.global.blur_sigma = args.number("blur", c.global.blur_sigma);
  hopnav::MapOptions world_options = c.map;
  if (args.has("world")) world_options.rasters = args.all("world");

  const hopnav::Map map = hopnav::build_map(c.map);
  const hopnav::Map world = hopnav::build_map_on_grid(world_options, map.grid());
  hopnav::Registrar registrar(map, c);
  registrar.table().table_for_window(registrar.table().min_x(), registrar.table().min_y());  // report its cost
  std::printf("map %d x %d at %.3f px/m; HOG table %.2f s, %.0f MiB; hog %s; search %s\n", map.width(),
              map.height(), map.px_per_m(), registrar.table().build_seconds(),
              registrar.table().memory_bytes() / 1048576.0, c.hog.to_json().dump().c_str(),
              c.search.to_json().dump().c_str());

  hopnav::CropTrialOptions o;
  o.count = static_cast<int>(args.number("count", 200));
  o.max_shift_px = args.number("shift", 15);
  o.min_texture = args.number("min-texture", 0);
  o.seed = static_cast<unsigned>(args.number("seed", 1));
  const auto matcher = hopnav::make_matcher(map, c, c.localizer, registrar);
  const hopnav::LocateNear locate = hopnav::locate_by(*matcher);
  const auto right = hopnav::run_crop_trials(map, world, registrar, o, locate);
  hopnav::CropTrialOptions wrong_o = o;
  wrong_o.wrong_offset_px = 120.0;
  wrong_o.seed = o.seed + 1;
  const auto wrong = hopnav::run_crop_trials(map, world, registrar, wrong_o, locate);

  std::vector<double> md_right, md_wrong, psr_right, psr_wrong;
  double ms = 0;
  cv::Point2d mean;
  for (const auto& t : right) mean += (t.result.centre - t.truth) / static_cast<double>(right.size());
  std::printf("local mean offset (%.2f, %.2f) px\n", mean.x, mean.y);
  for (const auto& t : right) md_right.push_back(t.result.md), psr_right.push_back(-t.result.psr), ms += t.ms;
  for (const auto& t : wrong) md_wrong.push_back(t.result.md), psr_wrong.push_back(-t.result.psr);
  std::printf("local: %zu crops: within 1 px %.1f %%, within 3 px %.1f %%, fixed %.1f %%, "
              "fixed+within 3 px %.1f %%, median error %.2f px, %.2f ms/search\n",
              right.size(), 100 * hopnav::fraction_within(right, 1, false),
              100 * hopnav::fraction_within(right, 3, false),
              100 * hopnav::fraction_within(right, 1e9, true),
              100 * hopnav::fraction_within(right, 3, true), hopnav::median_error_px(right),
              ms / static_cast<double>(right.size()));
  {
    std::vector<double> raw;
    for (const auto& t : right) raw.push_back(t.error_px);
    const DisplacementFit fit = errors_after_displacement(right);
    const std::vector<double>& relative = fit.residual_px;
    std::printf("table: within 1 / 1.5 px and median, against the georeference: %.1f %% / %.1f %% / %.2f px; "
                "after the pair's displacement: %.1f %% / %.1f %% / %.2f px\n",
                100 * share_within(raw, 1.0), 100 * share_within(raw, 1.5), hopnav::median(raw),
                100 * share_within(relative, 1.0), 100 * share_within(relative, 1.5),
                relative.empty() ? -1.0 : hopnav::median(relative));
    if (!fit.field_px.empty()) {
      // What a map's georeference error (map.georeference_sigma_m) is against
      // the world a flight over the second date sees: the field's size per axis.
      double squares = 0.0;
      cv::Point2d mean_field;
      for (const cv::Point2d& d : fit.field_px) {
        squares += d.dot(d);
        mean_field += d * (1.0 / static_cast<double>(fit.field_px.size()));
      }
      const double rms_axis_px = std::sqrt(squares / (2.0 * static_cast<double>(fit.field_px.size())));
      size_t largest = 0;
      for (size_t i = 0; i < fit.field_px.size(); ++i) {
        if (cv::norm(fit.field_px[i]) > cv::norm(fit.field_px[largest])) largest = i;
      }
      std::printf("displacement field at the crops: per-axis RMS %.2f px (%.2f m), mean (%.2f, %.2f) px, "
                  "largest (%.1f, %.1f) px at map (%.0f, %.0f)\n",
                  rms_axis_px, rms_axis_px / map.px_per_m(), mean_field.x, mean_field.y, fit.field_px[largest].x,
                  fit.field_px[largest].y, right[largest].truth.x, right[largest].truth.y);
    }
  }
  using hopnav::median;
  std::vector<double> best_errors;
  size_t best_within3 = 0;
  for (const auto& t : right) {
    best_errors.push_back(cv::norm(t.result.best_centre - t.truth));
    best_within3 += best_errors.back() <= 3.0;
  }
  std::printf("best candidate (accepted or not): median error %.2f px, within 3 px %.1f %%\n",
              median(best_errors), 100.0 * best_within3 / static_cast<double>(right.size()));
  std::printf("separation: MD right median %.3f, wrong median %.3f, AUC %.3f; PSR right median %.2f, "
              "wrong median %.2f, AUC %.3f; wrong searches accepted %.1f %%\n",
              median(md_right), median(md_wrong), hopnav::auc_lower_is_positive(md_right, md_wrong),
              -median(psr_right), -median(psr_wrong),
              hopnav::auc_lower_is_positive(psr_right, psr_wrong),
              100 * hopnav::fraction_within(wrong, 1e9, true));
  // Scores of the right searches that found the truth and of the wrong
  // ones, for choosing an acceptance test.
  std::vector<double> psr_found, md_found;
  for (const auto& t : right) {
    if (t.error_px <= 3.0) psr_found.push_back(t.result.psr), md_found.push_back(t.result.md);
  }
  std::vector<double> psr_w, md_w;
  for (const auto& t : wrong) psr_w.push_back(t.result.psr), md_w.push_back(t.result.md);
  const auto quantiles = [](std::vector<double> v) {
    std::string out;
    for (double q : {5.0, 25.0, 50.0, 75.0, 95.0}) {
      out += " " + std::to_string(hopnav::percentile(v, q)).substr(0, 5);
    }
    return out;
  };
  if (!psr_found.empty() && !psr_w.empty()) {
    std::printf("quantiles 5/25/50/75/95: within 3 px PSR%s MD%s; wrong PSR%s MD%s\n", quantiles(psr_found).c_str(),
                quantiles(md_found).c_str(), quantiles(psr_w).c_str(), quantiles(md_w).c_str());
  }
  if (args.has("global")) {
    hopnav::CropTrialOptions g = o;
    g.count = std::min(o.count, 60);
    const auto glob = hopnav::run_crop_trials(map, world, registrar, g, true);
    double gms = 0;
    cv::Point2d mean;
    for (const auto& t : glob) gms += t.ms, mean += (t.result.centre - t.truth) / static_cast<double>(glob.size());
    std::printf("global mean offset (%.2f, %.2f) px\n", mean.x, mean.y);
    if (args.has("verbose")) {
      for (const auto& t : glob) {
        std::printf("  truth %7.1f %7.1f  offset %7.2f %7.2f  score %.3f\n", t.truth.x, t.truth.y,
                    t.result.centre.x - t.truth.x, t.result.centre.y - t.truth.y, t.result.psr);
      }
    }
    std::printf("global (%s, blur %.1f): %zu crops: within 3 px %.1f %%, within 10 px %.1f %%, median error %.2f px, %.0f ms/search\n",
                c.global.signal.c_str(), c.global.blur_sigma, glob.size(), 100 * hopnav::fraction_within(glob, 3, false),
                100 * hopnav::fraction_within(glob, 10, false),
                hopnav::median_error_px(glob), gms / static_cast<double>(glob.size()));
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hop-bench-accuracy", argc, argv, run); }
