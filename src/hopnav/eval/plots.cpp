#include "hopnav/eval/plots.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {

constexpr int kMaxMapWidth = 1600;
const cv::Scalar kTruth(0, 200, 0), kRegistered(255, 120, 0), kPredicted(0, 0, 255), kFlow(0, 140, 255);

cv::Scalar colour_of(const std::string& method) {
  if (method == "hop") return kRegistered;
  if (method == "of_only") return kFlow;
  if (method == "ncc") return cv::Scalar(200, 0, 200);
  if (method == "hop_no_of") return cv::Scalar(120, 120, 0);
  return cv::Scalar(80, 80, 80);
}

// "Nice" tick step for a range: 1, 2 or 5 times a power of ten.
double tick_step(double range, int ticks) {
  const double raw = range / std::max(ticks, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * magnitude >= raw) return m * magnitude;
  }
  return 10.0 * magnitude;
}

struct Series {
  std::string label;
  cv::Scalar colour;
  std::vector<cv::Point2d> points;  // (x, y) in data units
};

// A line chart with axes, ticks and a legend.
cv::Mat chart(const std::string& title, const std::string& x_label, const std::string& y_label,
              const std::vector<Series>& series, cv::Size size, bool log_y = false) {
  cv::Mat img(size, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 70, right = 20, top = 36, bottom = 46;
  const cv::Rect plot(left, top, size.width - left - right, size.height - top - bottom);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  auto ty = [&](double y) { return log_y ? std::log10(std::max(y, 1e-3)) : y; };
  for (const auto& s : series) {
    for (const auto& p : s.points) {
      if (!std::isfinite(p.y)) continue;
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, ty(p.y)), y1 = std::max(y1, ty(p.y));
    }
  }
  if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (!log_y) y0 = std::min(y0, 0.0);
  if (x1 - x0 < 1e-9) x1 = x0 + 1;
  if (y1 - y0 < 1e-9) y1 = y0 + 1;
  auto px = [&](double x, double y) {
    return cv::Point(plot.x + static_cast<int>((x - x0) / (x1 - x0) * plot.width),
                     plot.y + plot.height - static_cast<int>((ty(y) - y0) / (y1 - y0) * plot.height));
  };
  cv::rectangle(img, plot, cv::Scalar(0, 0, 0), 1);
  const double xs = tick_step(x1 - x0, 8);
  for (double x = std::ceil(x0 / xs) * xs; x <= x1; x += xs) {
    const int u = px(x, log_y ? std::pow(10, y0) : y0).x;
    cv::line(img, {u, plot.y + plot.height}, {u, plot.y + plot.height + 5}, cv::Scalar(0, 0, 0));
    char t[32];
    std::snprintf(t, sizeof t, "%g", x);
    cv::putText(img, t, {u - 12, plot.y + plot.height + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
  }
  const double ys = log_y ? 1.0 : tick_step(y1 - y0, 6);
  for (double y = std::ceil(y0 / ys) * ys; y <= y1 + 1e-9; y += ys) {
    const int v = plot.y + plot.height - static_cast<int>((y - y0) / (y1 - y0) * plot.height);
    cv::line(img, {plot.x - 5, v}, {plot.x + plot.width, v}, cv::Scalar(225, 225, 225));
    char t[32];
    std::snprintf(t, sizeof t, "%g", log_y ? std::pow(10.0, y) : y);
    cv::putText(img, t, {4, v + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
  }
  cv::rectangle(img, plot, cv::Scalar(0, 0, 0), 1);
  for (const auto& s : series) {
    std::vector<cv::Point> line;
    for (const auto& p : s.points) {
      if (std::isfinite(p.y)) line.push_back(px(p.x, p.y));
    }
    cv::polylines(img, line, false, s.colour, 1, cv::LINE_AA);
  }
  cv::putText(img, title, {left, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(img, x_label, {plot.x + plot.width / 2 - 30, size.height - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0));
  cv::putText(img, y_label, {4, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  int lx = plot.x + plot.width - 150, ly = plot.y + 16;
  for (const auto& s : series) {
    cv::line(img, {lx, ly - 4}, {lx + 20, ly - 4}, s.colour, 2);
    cv::putText(img, s.label, {lx + 26, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    ly += 18;
  }
  return img;
}

double seconds(const MethodReport& r, size_t k) {
  return (r.frames[k].estimate.t_ns - r.frames.front().estimate.t_ns) * 1e-9;
}

}  // namespace

std::vector<std::string> write_plots(const Map& map, const std::vector<MethodReport>& reports, const std::string& dir) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> files;
  auto save = [&](const std::string& name, const cv::Mat& img) {
    const std::string file = (std::filesystem::path(dir) / name).string();
    if (!cv::imwrite(file, img)) throw Error("eval: cannot write " + file);
    files.push_back(file);
  };
  if (reports.empty() || reports.front().frames.empty()) return files;

  // The path over the map, as the paper's figure.
  const double scale = std::min(1.0, static_cast<double>(kMaxMapWidth) / map.width());
  cv::Mat canvas;
  cv::cvtColor(map.grey(), canvas, cv::COLOR_GRAY2BGR);
  cv::resize(canvas, canvas, cv::Size(), scale, scale, cv::INTER_AREA);
  std::vector<cv::Point> truth;
  for (const auto& f : reports.front().frames) truth.emplace_back(f.truth_px * scale);
  cv::polylines(canvas, truth, false, kTruth, 2, cv::LINE_AA);
  for (const auto& r : reports) {
    if (r.name == "of_only") {
      std::vector<cv::Point> path;
      for (const auto& f : r.frames) {
        if (f.estimate.has_position) path.emplace_back(f.estimate.map_px * scale);
      }
      cv::polylines(canvas, path, false, kFlow, 2, cv::LINE_AA);
    }
  }
  for (const auto& r : reports) {
    if (r.name != "hop") continue;
    for (const auto& f : r.frames) {
      if (!f.estimate.has_position) continue;
      const bool registered = f.estimate.accepted && f.estimate.state == TrackState::registered;
      cv::circle(canvas, f.estimate.map_px * scale, registered ? 2 : 3, registered ? kRegistered : kPredicted,
                 registered ? cv::FILLED : 1, cv::LINE_AA);
    }
  }
  cv::rectangle(canvas, cv::Rect(0, 0, 420, 78), cv::Scalar(0, 0, 0), cv::FILLED);
  int y = 18;
  for (auto [label, colour] : {std::pair{"ground truth", kTruth}, std::pair{"HOP registered", kRegistered},
                               std::pair{"HOP predicted (registration rejected)", kPredicted},
                               std::pair{"optical flow only", kFlow}}) {
    cv::putText(canvas, label, {8, y}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
    y += 18;
  }
  save("path.png", canvas);

  std::vector<Series> errors;
  for (const auto& r : reports) {
    Series s{r.name, colour_of(r.name), {}};
    for (size_t k = 0; k < r.frames.size(); ++k) {
      if (r.frames[k].estimate.has_position) s.points.emplace_back(seconds(r, k), r.frames[k].error_m);
    }
    errors.push_back(s);
  }
  save("error.png", chart("horizontal error against ground truth", "time (s)", "error (m, log)", errors,
                          cv::Size(1000, 420), true));

  for (const auto& r : reports) {
    if (r.name != "hop") continue;
    Series md{"MD (HOG distance)", cv::Scalar(255, 120, 0), {}}, psr{"PSR", cv::Scalar(0, 0, 220), {}};
    for (size_t k = 0; k < r.frames.size(); ++k) {
      const Estimate& e = r.frames[k].estimate;
      if (!e.accepted || e.level == SearchLevel::none) continue;
      md.points.emplace_back(seconds(r, k), e.md);
      if (std::isfinite(e.psr)) psr.points.emplace_back(seconds(r, k), e.psr);
    }
    cv::Mat top = chart("HOP: minimum distance MD per frame (tau_d decides)", "time (s)", "MD", {md},
                        cv::Size(1000, 300));
    cv::Mat bottom = chart("HOP: peak-to-sidelobe ratio PSR per frame", "time (s)", "PSR", {psr}, cv::Size(1000, 300));
    cv::Mat both;
    cv::vconcat(top, bottom, both);
    save("scores.png", both);
  }
  return files;
}

}  // namespace hopnav
