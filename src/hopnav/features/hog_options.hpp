#pragma once
#include <nlohmann/json.hpp>
#include <opencv2/objdetect.hpp>

namespace hopnav {
class JsonReader;

// HOG layout, as cv::HOGDescriptor understands it. Defaults are the paper's
// (cell 32, block 64, stride 32, 9 bins). The paper's 180 px crop is not a
// valid OpenCV window for these ((win - block) must be a multiple of the
// stride), so the window is 192 px: the nearest valid size that still covers
// the paper's whole crop (160 would drop 11 % of its width).
struct HogOptions {
  int cell = 32;
  int block = 64;
  int stride = 32;
  int bins = 9;
  int window = 192;
  // OpenCV's square-root gamma; off, as in HOGDescriptor's explicit constructor.
  bool gamma_correction = false;
  // L2-Hys clips normalised block entries here (OpenCV's default, fixed).
  static constexpr double kL2HysThreshold = 0.2;

  void read(JsonReader& in);  // validates the layout too
  nlohmann::json to_json() const;
  void validate() const;

  cv::HOGDescriptor make_descriptor() const;
  int blocks_per_side() const { return (window - block) / stride + 1; }
  int cells_per_block_side() const { return block / cell; }
  int block_histogram_size() const { return cells_per_block_side() * cells_per_block_side() * bins; }
  int descriptor_size() const { return blocks_per_side() * blocks_per_side() * block_histogram_size(); }
};

}  // namespace hopnav
