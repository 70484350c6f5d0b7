#pragma once
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hopnav/features/hog_options.hpp"
#include "hopnav/frame/camera_model.hpp"
#include "hopnav/frame/frame_rectifier.hpp"

namespace hopnav {
class JsonReader;

// Where in a frame, and with which HOG layout, the localiser matches it: chosen
// per frame from what the frame sees of the ground, so that no altitude needs a
// configuration of its own. A frame at 60 m sees ~56 m of ground; the 192-px
// window on a 2 px/m map needs 96 m, while at 300 m the same window is a
// fifth of the footprint. Every layout has the same number of cells across its
// window (the descriptor study: about a dozen separate places), so the MD
// scale stays comparable between layouts.
struct MatchingGeometryOptions {
  // Window sides to choose from, map px; the largest the frame covers is used.
  // Empty: the hog section's one fixed layout (the paper's).
  std::vector<int> windows = {192, 144, 96, 72, 60};
  int cells_across = 12;  // each layout's cell = window / cells_across (block 2 cells, stride 1 cell)
  // "view": the window is centred where the frame looks (its image centre on
  // the ground), so a tilted frame matches ground it sees; "nadir": centred
  // below the camera (the paper).
  std::string placement = "view";
  // The view centre is kept within this many altitudes of the nadir point: a
  // frame looking near the horizon would otherwise match distant, stretched
  // ground.
  double max_view_offset = 1.0;

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

// The HOG layouts a localiser may use, largest window first: one per window of
// `geometry`, or `hog` alone when it lists none. Throws on a window that
// cells_across does not divide or that makes no valid HOG layout.
std::vector<HogOptions> matching_layouts(const HogOptions& hog, const MatchingGeometryOptions& geometry);

// Ground offset (east, north metres) from the nadir point to where the window
// goes, for a camera at `altitude_m` with `attitude`.
cv::Point2d window_offset_m(const CameraOptions& camera, const Eigen::Quaterniond& attitude, double altitude_m,
                            const MatchingGeometryOptions& geometry);

// The largest layout whose window the rectified frame covers to at least
// min_coverage, centred in it; -1 when none does.
int choose_layout(const RectifiedFrame& frame, const std::vector<HogOptions>& layouts, double min_coverage);

}  // namespace hopnav
