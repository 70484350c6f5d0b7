#include "hopnav/features/hog_options.hpp"

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
// cv::HOGDescriptor defaults we keep fixed: 1-px derivative aperture, the
// block Gaussian from the block size, L2-Hys normalisation (kL2HysThreshold).
constexpr int kDerivAperture = 1;
constexpr double kWinSigmaFromBlock = -1.0;
constexpr int kPyramidLevels = cv::HOGDescriptor::DEFAULT_NLEVELS;
constexpr int kMaxSide = 4096;
}  // namespace

void HogOptions::read(JsonReader& in) {
  cell = in.integer("cell", cell, 2, kMaxSide, "HOG cell side, px (paper: 32)");
  block = in.integer("block", block, 2, kMaxSide, "HOG block side, px (paper: 64)");
  stride = in.integer("stride", stride, 1, kMaxSide, "HOG block stride, px (paper: 32)");
  bins = in.integer("bins", bins, 2, 180, "orientation bins per cell (paper: 9)");
  window = in.integer("window", window, 2, kMaxSide, "side of the frame window matched on the map, px (paper: s_i = 180; 192 fits the 32-px layout)");
  gamma_correction = in.boolean("gamma_correction", gamma_correction, "OpenCV's square-root gamma before the gradients");
  try {
    validate();
  } catch (const Error& e) {
    throw Error("config: '" + in.key_path("") + "' " + e.what());
  }
}

void HogOptions::validate() const {
  if (block % cell != 0) throw Error("hog: block must be a multiple of cell");
  if (block > window) throw Error("hog: block must not exceed window");
  if ((window - block) % stride != 0) {
    throw Error("hog: (window - block) must be a multiple of stride (OpenCV's HOG rule)");
  }
  if (stride % cell != 0) throw Error("hog: stride must be a multiple of cell");
}

nlohmann::json HogOptions::to_json() const {
  return {{"cell", cell}, {"block", block}, {"stride", stride}, {"bins", bins},
          {"window", window}, {"gamma_correction", gamma_correction}};
}

cv::HOGDescriptor HogOptions::make_descriptor() const {
  return cv::HOGDescriptor(cv::Size(window, window), cv::Size(block, block),
                           cv::Size(stride, stride), cv::Size(cell, cell), bins, kDerivAperture,
                           kWinSigmaFromBlock, cv::HOGDescriptor::L2Hys, HogOptions::kL2HysThreshold,
                           gamma_correction, kPyramidLevels, false);
}

}  // namespace hopnav
