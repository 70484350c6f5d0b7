#include "hopnav/search/feature_search.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <vector>

#include "hopnav/core/error.hpp"

namespace hopnav {

FeatureSearch::FeatureSearch(const FeatureSearchOptions& options) : options_(options) {
  if (options.detector == "orb") {
    detector_ = cv::ORB::create(options.features);
    matcher_ = cv::DescriptorMatcher::create(cv::DescriptorMatcher::BRUTEFORCE_HAMMING);
  } else if (options.detector == "sift") {
    detector_ = cv::SIFT::create(options.features);
    matcher_ = cv::DescriptorMatcher::create(cv::DescriptorMatcher::BRUTEFORCE);
  } else {
    throw Error("search: unknown feature detector '" + options.detector + "' (orb, sift)");
  }
}

FeatureResult FeatureSearch::locate(const cv::Mat& map_grey, const cv::Mat& window, cv::Point2d predicted_centre,
                                    int search_side) const {
  FeatureResult r;
  r.centre = predicted_centre;
  const int side_x = window.cols + search_side, side_y = window.rows + search_side;
  const cv::Rect wanted(static_cast<int>(std::lround(predicted_centre.x)) - side_x / 2,
                        static_cast<int>(std::lround(predicted_centre.y)) - side_y / 2, side_x, side_y);
  const cv::Rect area = wanted & cv::Rect(0, 0, map_grey.cols, map_grey.rows);
  if (area.width < window.cols || area.height < window.rows) return r;

  std::vector<cv::KeyPoint> frame_points, map_points;
  cv::Mat frame_descriptors, map_descriptors;
  detector_->detectAndCompute(window, cv::noArray(), frame_points, frame_descriptors);
  detector_->detectAndCompute(map_grey(area), cv::noArray(), map_points, map_descriptors);
  if (frame_points.size() < 2 || map_points.size() < 2) return r;

  std::vector<std::vector<cv::DMatch>> knn;
  matcher_->knnMatch(frame_descriptors, map_descriptors, knn, 2);
  std::vector<cv::Point2f> from, to;
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance >= options_.ratio * m[1].distance) continue;
    from.push_back(frame_points[static_cast<size_t>(m[0].queryIdx)].pt);
    to.push_back(map_points[static_cast<size_t>(m[0].trainIdx)].pt + cv::Point2f(area.tl()));
  }
  r.matches = static_cast<int>(from.size());
  constexpr int kHomographyPoints = 4;
  if (r.matches < std::max(kHomographyPoints, options_.min_inliers)) return r;
  cv::Mat inlier_mask;
  const cv::Mat h = cv::findHomography(from, to, cv::RANSAC, options_.ransac_px, inlier_mask);
  if (h.empty()) return r;
  r.inliers = cv::countNonZero(inlier_mask);
  if (r.inliers < options_.min_inliers) return r;
  std::vector<cv::Point2d> centre = {{window.cols / 2.0, window.rows / 2.0}}, on_map;
  cv::perspectiveTransform(centre, on_map, h);
  if (!std::isfinite(on_map[0].x) || !std::isfinite(on_map[0].y)) return r;
  r.accepted = true;
  r.centre = on_map[0];
  return r;
}

}  // namespace hopnav
