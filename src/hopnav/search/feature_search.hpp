#pragma once
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <string>

namespace hopnav {

// The feature-based registration practitioners reach for first: keypoints and
// binary/float descriptors (ORB or SIFT) in the frame window and in the map
// square around the prediction, nearest-neighbour matches with Lowe's ratio
// test, and a RANSAC homography from window to map. A side-by-side baseline
// for HOP (README, "Side by side"), not part of the method.
struct FeatureSearchOptions {
  std::string detector = "orb";  // "orb" or "sift"
  int features = 500;            // keypoints kept per image
  double ratio = 0.8;            // best / second-best descriptor distance
  double ransac_px = 3.0;        // homography inlier reprojection error, map px
  int min_inliers = 12;          // fewer: no fix
};

struct FeatureResult {
  bool accepted = false;
  cv::Point2d centre;   // where the window's centre falls on the map, map px
  int matches = 0;      // after the ratio test
  int inliers = 0;      // of the RANSAC homography
};

// Matches `window` (already north-up at the map's scale) within the map
// square of side window + search_side centred on `predicted_centre`.
class FeatureSearch {
 public:
  explicit FeatureSearch(const FeatureSearchOptions& options);
  FeatureResult locate(const cv::Mat& map_grey, const cv::Mat& window, cv::Point2d predicted_centre,
                       int search_side) const;

 private:
  FeatureSearchOptions options_;
  cv::Ptr<cv::Feature2D> detector_;
  cv::Ptr<cv::DescriptorMatcher> matcher_;
};

}  // namespace hopnav
