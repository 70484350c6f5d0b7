#include "hopnav/sim/synthetic_terrain.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
// Noise cells per octave wavelength: a smoothed noise field whose bumps are
// about a wavelength apart.
constexpr double kCellsPerWavelength = 4.0;
// The finest octave: wavelengths down to this many terrain cells.
constexpr double kFinestWavelengthCells = 4.0;
}  // namespace

Terrain synthetic_terrain(const MapGrid& grid, const TerrainOptions& options, std::mt19937_64& rng) {
  if (options.relief_m <= 0.0) throw Error("terrain: synthetic relief needs relief_m > 0");
  const double width_m = grid.width / grid.px_per_m, height_m = grid.height / grid.px_per_m;
  const double finest_m = kFinestWavelengthCells / grid.px_per_m;
  cv::Mat sum(grid.height, grid.width, CV_32F, cv::Scalar(0));
  std::normal_distribution<float> white(0.0F, 1.0F);
  for (double wavelength = options.wavelength_m; wavelength >= finest_m; wavelength /= 2.0) {
    // White noise on a coarse lattice, smoothed and interpolated up: a field
    // of bumps about one wavelength wide.
    const double cell_m = wavelength / kCellsPerWavelength;
    const int cols = std::max(2, static_cast<int>(std::ceil(width_m / cell_m)) + 3);
    const int rows = std::max(2, static_cast<int>(std::ceil(height_m / cell_m)) + 3);
    cv::Mat lattice(rows, cols, CV_32F);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) lattice.at<float>(r, c) = white(rng);
    cv::GaussianBlur(lattice, lattice, cv::Size(0, 0), 1.0);
    cv::Mat octave;
    cv::resize(lattice, octave, cv::Size(grid.width, grid.height), 0, 0, cv::INTER_CUBIC);
    cv::Scalar mean, sd;
    cv::meanStdDev(octave, mean, sd);
    if (sd[0] <= 0.0) continue;
    const double amplitude = std::pow(wavelength / options.wavelength_m, options.hurst);
    sum += (octave - mean[0]) * (amplitude / sd[0]);
  }
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(sum, &lo, &hi);
  if (hi <= lo) throw Error("terrain: the synthetic relief came out flat (grid too small?)");
  cv::Mat heights = (sum - lo) * (options.relief_m / (hi - lo));
  return Terrain(grid, heights);
}

}  // namespace hopnav
