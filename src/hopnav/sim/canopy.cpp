#include "hopnav/sim/canopy.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
// Crowns narrower than this many cells (ditches, hedgerow shadows, single
// dark pixels) are not trees: a morphological opening removes them.
constexpr int kOpeningCells = 3;
constexpr int kGreyLevels = 256;

// `image` (the world's grid, px_per_m `from_ppm`) resampled onto `grid`,
// which shares its outer corner; cells beyond the image stay `fill`.
cv::Mat on_grid(const cv::Mat& image, double from_ppm, const MapGrid& grid, int interpolation, const cv::Scalar& fill) {
  const double r = grid.px_per_m / from_ppm;
  const cv::Size scaled(std::max(1, static_cast<int>(std::lround(image.cols * r))),
                        std::max(1, static_cast<int>(std::lround(image.rows * r))));
  cv::Mat resampled;
  cv::resize(image, resampled, scaled, 0, 0, r < 1.0 ? cv::INTER_AREA : interpolation);
  cv::Mat out(grid.height, grid.width, image.type(), fill);
  const cv::Rect common = cv::Rect(cv::Point(), scaled) & cv::Rect(0, 0, grid.width, grid.height);
  resampled(common).copyTo(out(common));
  return out;
}
}  // namespace

cv::Mat canopy_heights(const Map& world, const MapGrid& grid, const CanopyOptions& o) {
  if (world.colour().empty()) throw Error("terrain.canopy: needs colour world imagery (it finds trees by their green)");
  const cv::Mat bgr = on_grid(world.colour(), world.px_per_m(), grid, cv::INTER_LINEAR, cv::Scalar::all(0));
  const cv::Mat valid = on_grid(world.valid(), world.px_per_m(), grid, cv::INTER_NEAREST, cv::Scalar(0)) == 255;
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  // The grey level below which `share` of the valid cells lie.
  std::array<double, kGreyLevels> histogram{};
  double total = 0.0;
  for (int y = 0; y < grey.rows; ++y) {
    const uchar* g = grey.ptr<uchar>(y);
    const uchar* ok = valid.ptr<uchar>(y);
    for (int x = 0; x < grey.cols; ++x) {
      if (ok[x] == 0) continue;
      histogram[g[x]] += 1.0;
      total += 1.0;
    }
  }
  if (total == 0.0) throw Error("terrain.canopy: the world imagery covers none of the map");
  int threshold = 0;
  for (double below = 0.0; threshold < kGreyLevels - 1 && below + histogram[static_cast<size_t>(threshold)] <= o.share * total;
       ++threshold) {
    below += histogram[static_cast<size_t>(threshold)];
  }
  cv::Mat mask(grid.height, grid.width, CV_8U, cv::Scalar(0));
  for (int y = 0; y < grey.rows; ++y) {
    const cv::Vec3b* c = bgr.ptr<cv::Vec3b>(y);
    const uchar* g = grey.ptr<uchar>(y);
    const uchar* ok = valid.ptr<uchar>(y);
    uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < grey.cols; ++x) {
      const int excess_green = 2 * c[x][1] - c[x][2] - c[x][0];
      m[x] = ok[x] != 0 && g[x] < threshold && excess_green > 0 ? 255 : 0;
    }
  }
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(kOpeningCells, kOpeningCells)));
  cv::Mat heights;
  mask.convertTo(heights, CV_32F, o.height_m / 255.0);
  const double sigma_cells = o.smooth_m * grid.px_per_m;
  if (sigma_cells > 0.0) cv::GaussianBlur(heights, heights, cv::Size(0, 0), sigma_cells);
  return heights;
}

Terrain surface_with_canopy(const Terrain* ground, const MapGrid& grid, const cv::Mat& canopy) {
  cv::Mat heights = canopy.clone();
  if (ground != nullptr) {
    for (int y = 0; y < grid.height; ++y) {
      float* h = heights.ptr<float>(y);
      const double north = grid.origin_north - (y + 0.5) / grid.px_per_m;
      for (int x = 0; x < grid.width; ++x) {
        h[x] += static_cast<float>(ground->height_at({grid.origin_east + (x + 0.5) / grid.px_per_m, north}));
      }
    }
  }
  return Terrain(grid, heights);
}

double canopy_cover(const cv::Mat& canopy, double height_m) {
  return canopy.empty() ? 0.0 : cv::countNonZero(canopy > 0.5 * height_m) / static_cast<double>(canopy.total());
}

}  // namespace hopnav
