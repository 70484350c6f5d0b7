#include "hopnav/eval/crop_trials.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "hopnav/core/error.hpp"
#include "hopnav/core/statistics.hpp"

namespace hopnav {
namespace {
// Draws per wanted frame before giving up on finding valid, textured places.
constexpr int kAttemptsPerFrame = 200;
}  // namespace

double texture_of(const cv::Mat& grey) {
  cv::Mat gx, gy, mag;
  cv::Sobel(grey, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  cv::magnitude(gx, gy, mag);
  return cv::mean(mag)[0];
}

std::vector<CropTrial> run_crop_trials(const Map& map, const Map& world, Registrar& registrar,
                                       const CropTrialOptions& o, bool global) {
  return run_crop_trials(map, world, registrar, o, [&](const cv::Mat& frame, cv::Point2d predicted) {
    return global ? registrar.locate_global(frame) : registrar.locate_near(frame, predicted);
  });
}

LocateNear locate_by(Matcher& matcher) {
  return [&matcher](const cv::Mat& frame, cv::Point2d predicted) {
    RectifiedFrame f;
    f.image = frame;
    f.covered = cv::Mat(frame.size(), CV_8U, cv::Scalar(255));
    const LocalMatch m = matcher.match_near(f, predicted);
    Registration r;
    r.fixed = m.fixed;
    r.level = m.level;
    r.centre = m.centre;
    r.best_centre = m.centre;
    r.md = m.md;
    r.psr = m.psr;
    r.evaluated = m.evaluated;
    return r;
  };
}

std::vector<CropTrial> run_crop_trials(const Map& map, const Map& world, Registrar& registrar,
                                       const CropTrialOptions& o, const LocateNear& locate) {
  if (!(map.grid() == world.grid())) throw Error("trials: world and map must share one grid");
  const int window = registrar.table().window();
  const int side = window + 2 * o.frame_margin;
  const HogTileCache& table = registrar.table();
  // Keep the truth where the whole search square is on the table, so that
  // every trial can succeed.
  const double reach = o.max_shift_px + o.wrong_offset_px + 32.0;
  const int lo_x = table.min_x() + static_cast<int>(reach), hi_x = table.max_x() - static_cast<int>(reach);
  const int lo_y = table.min_y() + static_cast<int>(reach), hi_y = table.max_y() - static_cast<int>(reach);
  if (hi_x < lo_x || hi_y < lo_y) throw Error("trials: the map is too small for this search");

  const cv::Mat both_valid = map.valid() & world.valid();
  std::mt19937 rng(o.seed);
  std::uniform_int_distribution<int> pick_x(lo_x, hi_x), pick_y(lo_y, hi_y);
  std::uniform_real_distribution<double> pick_shift(-o.max_shift_px, o.max_shift_px);
  std::uniform_real_distribution<double> pick_angle(0.0, 2.0 * CV_PI);

  std::vector<CropTrial> trials;
  for (int attempt = 0; static_cast<int>(trials.size()) < o.count &&
                        attempt < o.count * kAttemptsPerFrame; ++attempt) {
    const cv::Point window_tl(pick_x(rng), pick_y(rng));
    const cv::Rect crop(window_tl.x - o.frame_margin, window_tl.y - o.frame_margin, side, side);
    if ((crop & cv::Rect(0, 0, map.width(), map.height())) != crop) continue;
    if (cv::countNonZero(both_valid(crop)) != crop.area()) continue;
    const cv::Mat frame = world.grey()(crop).clone();
    CropTrial t;
    t.texture = texture_of(frame);
    if (t.texture < o.min_texture) continue;
    t.truth = registrar.centre_of(cv::Point2d(window_tl));
    t.predicted = t.truth + cv::Point2d(pick_shift(rng), pick_shift(rng));
    if (o.wrong_offset_px > 0.0) {
      const double a = pick_angle(rng);
      t.predicted += o.wrong_offset_px * cv::Point2d(std::cos(a), std::sin(a));
    }
    const auto start = std::chrono::steady_clock::now();
    t.result = locate(frame, t.predicted);
    t.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    t.error_px = cv::norm(t.result.centre - t.truth);
    trials.push_back(t);
  }
  return trials;
}

double auc_lower_is_positive(const std::vector<double>& positives,
                             const std::vector<double>& negatives) {
  if (positives.empty() || negatives.empty()) throw Error("auc: needs both classes");
  double wins = 0.0;
  for (double p : positives) {
    for (double n : negatives) wins += p < n ? 1.0 : (p == n ? 0.5 : 0.0);
  }
  return wins / (static_cast<double>(positives.size()) * static_cast<double>(negatives.size()));
}

double fraction_within(const std::vector<CropTrial>& trials, double px, bool require_fixed) {
  if (trials.empty()) return 0.0;
  size_t ok = 0;
  for (const auto& t : trials) ok += (t.error_px <= px && (!require_fixed || t.result.fixed));
  return static_cast<double>(ok) / static_cast<double>(trials.size());
}

double median_error_px(const std::vector<CropTrial>& trials) {
  std::vector<double> e;
  for (const auto& t : trials) e.push_back(t.error_px);
  return median(e);
}

}  // namespace hopnav
