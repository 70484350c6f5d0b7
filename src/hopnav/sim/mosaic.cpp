#include "hopnav/sim/mosaic.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
// Draws per patch before giving up: a patch is redrawn when its rotated square
// leaves the source's data.
constexpr int kDrawsPerPatch = 100;

// Patch pixel (x, y), relative to the patch centre, maps to
// source centre + R(angle) * mirror * (x, y).
cv::Mat patch_to_source(cv::Point2d source_centre, double angle, bool mirror, int cell) {
  const double c = std::cos(angle), s = std::sin(angle), m = mirror ? -1.0 : 1.0;
  const double half = (cell - 1) / 2.0;
  cv::Mat a = (cv::Mat_<double>(2, 3) << c * m, -s, 0.0, s * m, c, 0.0);
  a.at<double>(0, 2) = source_centre.x - (a.at<double>(0, 0) * half + a.at<double>(0, 1) * half);
  a.at<double>(1, 2) = source_centre.y - (a.at<double>(1, 0) * half + a.at<double>(1, 1) * half);
  return a;
}

cv::Mat warp(const cv::Mat& source, const cv::Mat& to_source, int cell, int interpolation) {
  cv::Mat out;
  cv::warpAffine(source, out, to_source, cv::Size(cell, cell), interpolation | cv::WARP_INVERSE_MAP,
                 cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

}  // namespace

Mosaic make_mosaic(const std::vector<MosaicSource>& sources, const MosaicOptions& o,
                   const std::function<void(int, int)>& progress) {
  if (sources.empty()) throw Error("mosaic: no sources");
  if (!(o.megapixels > 0.0) || !(o.px_per_m > 0.0) || o.cell_px < 16) {
    throw Error("mosaic: megapixels and px_per_m must be positive and cell_px at least 16");
  }
  const double reach = o.cell_px * std::sqrt(0.5) + 1.0;  // half-diagonal of a patch
  for (const auto& s : sources) {
    if (s.first.type() != CV_8UC1 || s.second.size() != s.first.size() || s.valid.size() != s.first.size()) {
      throw Error("mosaic: source '" + s.name + "' must be two 8-bit grey dates with a mask, one size");
    }
    if (s.first.cols < 2 * reach || s.first.rows < 2 * reach) {
      throw Error("mosaic: source '" + s.name + "' is smaller than a rotated patch; lower cell_px");
    }
  }
  // Bilinear sampling at a patch pixel reads its neighbours: they must be data too.
  std::vector<cv::Mat> usable;
  for (const auto& s : sources) {
    cv::Mat eroded;
    cv::erode(s.valid, eroded, cv::Mat::ones(3, 3, CV_8U), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    usable.push_back(eroded);
  }
  const int side = static_cast<int>(std::lround(std::sqrt(o.megapixels * 1e6)));
  const int patches_per_side = (side + o.cell_px - 1) / o.cell_px;
  MapGrid grid;
  grid.centre = o.centre;
  grid.px_per_m = o.px_per_m;
  grid.width = grid.height = side;
  grid.origin_east = -side / 2.0 / o.px_per_m;
  grid.origin_north = side / 2.0 / o.px_per_m;

  cv::Mat first(side, side, CV_8UC1, cv::Scalar(0)), second(side, side, CV_8UC1, cv::Scalar(0));
  std::mt19937 rng(o.seed);
  std::uniform_int_distribution<size_t> pick_source(0, sources.size() - 1);
  std::uniform_real_distribution<double> pick_angle(0.0, 2.0 * CV_PI), unit(0.0, 1.0);
  const cv::Mat all_valid(o.cell_px, o.cell_px, CV_8UC1, cv::Scalar(255));
  int placed = 0;
  for (int py = 0; py < patches_per_side; ++py) {
    for (int px = 0; px < patches_per_side; ++px) {
      const cv::Rect cell(px * o.cell_px, py * o.cell_px, o.cell_px, o.cell_px);
      const cv::Rect on_map = cell & cv::Rect(0, 0, side, side);
      bool done = false;
      for (int draw = 0; draw < kDrawsPerPatch && !done; ++draw) {
        const MosaicSource& s = sources[pick_source(rng)];
        const cv::Point2d centre(reach + unit(rng) * (s.first.cols - 2 * reach),
                                 reach + unit(rng) * (s.first.rows - 2 * reach));
        const cv::Mat to_source = patch_to_source(centre, pick_angle(rng), unit(rng) < 0.5, o.cell_px);
        const cv::Mat valid = warp(usable[&s - sources.data()], to_source, o.cell_px, cv::INTER_NEAREST);
        if (static_cast<size_t>(cv::countNonZero(valid == all_valid)) != valid.total()) continue;
        const cv::Rect part(0, 0, on_map.width, on_map.height);
        warp(s.first, to_source, o.cell_px, cv::INTER_LINEAR)(part).copyTo(first(on_map));
        warp(s.second, to_source, o.cell_px, cv::INTER_LINEAR)(part).copyTo(second(on_map));
        done = true;
        ++placed;
      }
      if (!done) throw Error("mosaic: no source has room for a patch of " + std::to_string(o.cell_px) + " px");
    }
    if (progress) progress(py + 1, patches_per_side);
  }
  std::vector<std::string> names;
  for (const auto& s : sources) names.push_back(s.name);
  cv::Mat valid(side, side, CV_8UC1, cv::Scalar(255));
  Map map(grid, first, valid.clone(), names);
  Map world(grid, second, valid, names);
  return {std::move(map), std::move(world), placed};
}

}  // namespace hopnav
