#pragma once
#include <functional>
#include <string>
#include <vector>

#include "hopnav/geo/map.hpp"

namespace hopnav {

// One piece of real imagery for a mosaic, at the mosaic's px_per_m: the map
// date and the other date on the same grid (the same Map twice for a
// single-date source).
struct MosaicSource {
  std::string name;
  cv::Mat first;   // CV_8UC1, the map's date
  cv::Mat second;  // CV_8UC1, the flight's date, same size
  cv::Mat valid;   // CV_8UC1, 255 where both dates have data
};

struct MosaicOptions {
  double megapixels = 250.0;  // of the square mosaic
  double px_per_m = 3.15;     // the paper's map scale
  // Side of one patch. Each patch is a square cut from a random source at a
  // random rotation and mirroring, so the mosaic does not repeat itself under
  // translation even though its sources are few.
  int cell_px = 320;
  unsigned seed = 1;
  LatLon centre{60.40, 22.46};  // where the local projection is centred
};

struct Mosaic {
  Map map;    // first date
  Map world;  // second date, same grid
  int patches = 0;
};

// A large test map of real texture: a patchwork of rotated, mirrored cuts of
// the sources. `progress(done, total)` after each row of patches.
Mosaic make_mosaic(const std::vector<MosaicSource>& sources, const MosaicOptions& options,
                   const std::function<void(int, int)>& progress = {});

}  // namespace hopnav
