#include "hopnav/search/registrar.hpp"

#include <cmath>

#include "hopnav/core/error.hpp"
#include "hopnav/features/descriptor_distance.hpp"

namespace hopnav {

Registrar::Registrar(const Map& map, const HopConfig& config, cv::Rect table_area,
                     std::shared_ptr<SharedGlobalSearch> global)
    : map_(map),
      config_(config),
      table_(map.grey(), config.hog, config.hog_cache, table_area),
      frame_hog_(config.hog),
      search_(table_, config.search),
      global_(global ? std::move(global) : std::make_shared<SharedGlobalSearch>(map, config.global)) {}

cv::Point2d Registrar::top_left_of(cv::Point2d centre) const {
  const double half = (config_.hog.window - 1) / 2.0;  // pixel centres: 0 .. window-1
  return {centre.x - half, centre.y - half};
}

cv::Point2d Registrar::centre_of(cv::Point2d top_left) const {
  const double half = (config_.hog.window - 1) / 2.0;
  return {top_left.x + half, top_left.y + half};
}

cv::Mat Registrar::frame_window(const cv::Mat& frame) const {
  const int w = config_.hog.window;
  if (frame.type() != CV_8UC1) throw Error("registration: the frame must be 8-bit grey");
  if (frame.cols < w || frame.rows < w) {
    throw Error("registration: the frame (" + std::to_string(frame.cols) + "x" +
                std::to_string(frame.rows) + ") is smaller than the " + std::to_string(w) +
                " px window");
  }
  return frame(cv::Rect((frame.cols - w) / 2, (frame.rows - w) / 2, w, w));
}

FrameDescriptor Registrar::frame_descriptor(const cv::Mat& frame) const {
  const int w = config_.hog.window;
  return FrameDescriptor(frame_hog_.compute(frame, {(frame.cols - w) / 2, (frame.rows - w) / 2}));
}

Registration Registrar::locate_near(const cv::Mat& frame, cv::Point2d predicted_centre) {
  frame_window(frame);  // validates
  const SearchResult r = search_.search(frame_descriptor(frame), top_left_of(predicted_centre));
  Registration out;
  out.fixed = r.accepted;
  out.level = r.level;
  out.centre = centre_of(r.top_left);
  out.best_centre = centre_of(r.best_top_left);
  out.position = map_.pixel_to_latlon(out.centre);
  out.md = r.md;
  out.psr = r.psr;
  out.evaluated = r.evaluated;
  return out;
}

Registration Registrar::locate_global(const cv::Mat& frame, cv::Point2d near, double radius_px, bool hog_md) {
  const cv::Mat window = frame_window(frame);
  cv::Rect allowed;
  if (radius_px > 0.0) {
    const cv::Point2d tl = top_left_of(near);
    allowed = cv::Rect(static_cast<int>(tl.x - radius_px), static_cast<int>(tl.y - radius_px),
                       static_cast<int>(2 * radius_px) + 1, static_cast<int>(2 * radius_px) + 1);
    if ((allowed & cv::Rect(0, 0, map_.width(), map_.height())).area() == 0) return Registration{};
  }
  const GlobalResult g = global_->get().locate(window, allowed);
  Registration out;
  out.level = SearchLevel::global;
  if (!g.found) return out;
  out.found = true;
  out.centre = centre_of(g.top_left);
  out.best_centre = out.centre;
  out.position = map_.pixel_to_latlon(out.centre);
  out.psr = g.psr;
  if (!hog_md) return out;
  // The same acceptance test as the local search: MD of HOG at the peak.
  const cv::Point at(static_cast<int>(std::lround(g.top_left.x)),
                     static_cast<int>(std::lround(g.top_left.y)));
  if (table_.contains_window(at.x, at.y)) {
    out.md = table_.distance_at(at.x, at.y, frame_descriptor(frame));
  }
  out.fixed = out.md <= config_.search.distance_threshold;
  return out;
}

}  // namespace hopnav
