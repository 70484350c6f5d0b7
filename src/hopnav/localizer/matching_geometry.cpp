#include "hopnav/localizer/matching_geometry.hpp"

#include <algorithm>
#include <cmath>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"

namespace hopnav {

void MatchingGeometryOptions::read(JsonReader& in) {
  windows = in.integers("windows", windows, 16, 4096,
                        "window sides the localiser chooses from per frame, map px: the largest the frame covers; "
                        "empty = the hog section's fixed layout (the paper)");
  cells_across = in.integer("cells_across", cells_across, 2, 64,
                            "HOG cells across each of those windows (cell = window / cells_across)");
  placement = in.choice("placement", placement, {"view", "nadir"},
                        "view: the window is centred where the frame looks; nadir: below the camera (the paper)");
  max_view_offset = in.number("max_view_offset", max_view_offset, 0.0, 10.0,
                              "the view centre is kept within this many altitudes of the nadir point");
}

nlohmann::json MatchingGeometryOptions::to_json() const {
  return {{"windows", windows},
          {"cells_across", cells_across},
          {"placement", placement},
          {"max_view_offset", max_view_offset}};
}

std::vector<HogOptions> matching_layouts(const HogOptions& hog, const MatchingGeometryOptions& geometry) {
  if (geometry.windows.empty()) return {hog};
  std::vector<int> windows = geometry.windows;
  std::sort(windows.rbegin(), windows.rend());
  windows.erase(std::unique(windows.begin(), windows.end()), windows.end());
  std::vector<HogOptions> out;
  for (int w : windows) {
    if (w % geometry.cells_across != 0) {
      throw Error("config: 'localizer.geometry.windows': " + std::to_string(w) + " px is not a multiple of " +
                  std::to_string(geometry.cells_across) + " cells");
    }
    HogOptions layout = hog;
    layout.window = w;
    layout.cell = w / geometry.cells_across;
    layout.block = 2 * layout.cell;
    layout.stride = layout.cell;
    layout.validate();
    out.push_back(layout);
  }
  return out;
}

cv::Point2d window_offset_m(const CameraOptions& camera, const Eigen::Quaterniond& attitude, double altitude_m,
                            const MatchingGeometryOptions& geometry) {
  if (geometry.placement != "view") return {0.0, 0.0};
  // The pose's ground origin is the nadir point, so the ground point is the offset.
  const CameraPose pose{{0.0, 0.0}, altitude_m, attitude};
  const auto seen = ground_point(camera, pose, {(camera.width - 1) / 2.0, (camera.height - 1) / 2.0});
  if (!seen) return {0.0, 0.0};  // the image centre sees sky: stay below the camera
  cv::Point2d offset = *seen;
  const double limit = geometry.max_view_offset * altitude_m;
  const double length = std::hypot(offset.x, offset.y);
  if (length > limit) offset *= limit / length;
  return offset;
}

int choose_layout(const RectifiedFrame& frame, const std::vector<HogOptions>& layouts, double min_coverage) {
  for (size_t i = 0; i < layouts.size(); ++i) {
    if (layouts[i].window <= frame.covered.cols && frame.coverage(layouts[i].window) >= min_coverage) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace hopnav
