// The feature baseline (ORB / SIFT + RANSAC homography) of the side-by-side
// benchmark: it must find crops where they are, and give up on frames
// without texture, or the comparison with HOP is not fair.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"
#include "hopnav/search/feature_search.hpp"
#include "support/demo_maps.hpp"

namespace {

constexpr int kWindow = 192;
constexpr int kSearchSide = 40;

hopnav::FeatureSearch search(const std::string& detector) {
  hopnav::FeatureSearchOptions o;
  o.detector = detector;
  return hopnav::FeatureSearch(o);
}

class FeatureSearchDetectors : public testing::TestWithParam<std::string> {};

// Second-date crops (the demo pair: ~2 px georeference shift between dates)
// predicted up to 15 px off: what is accepted is within 4 px of where it was
// cut, nearly always.
TEST_P(FeatureSearchDetectors, FindsSecondDateCropsNearTheirPlace) {
  const hopnav::Map& map = hopnav::test::demo_map();
  const hopnav::Map& world = hopnav::test::demo_world();
  const hopnav::FeatureSearch s = search(GetParam());
  cv::RNG rng(7);
  int found = 0, near = 0;
  constexpr int kCrops = 20;
  for (int k = 0; k < kCrops; ++k) {
    const cv::Point tl(rng.uniform(150, map.width() - kWindow - 150), rng.uniform(150, map.height() - kWindow - 150));
    const cv::Point2d centre(tl.x + kWindow / 2.0, tl.y + kWindow / 2.0);
    const cv::Point2d predicted = centre + cv::Point2d(rng.uniform(-15.0, 15.0), rng.uniform(-15.0, 15.0));
    const hopnav::FeatureResult r =
        s.locate(map.grey(), world.grey()(cv::Rect(tl, cv::Size(kWindow, kWindow))), predicted, kSearchSide);
    found += r.accepted;
    near += r.accepted && cv::norm(r.centre - centre) < 4.0;
    if (r.accepted) {
      EXPECT_GE(r.inliers, 12);
      EXPECT_LE(r.inliers, r.matches);
    }
  }
  std::printf("%s: %d of %d accepted, %d within 4 px\n", GetParam().c_str(), found, kCrops, near);
  // Measured: ORB 9 accepted, 8 of them within 4 px (10 m pixels across two
  // dates are hard on FAST corners); SIFT 18 accepted, all within 4 px.
  EXPECT_GE(near, GetParam() == "orb" ? 6 : 16) << found << " accepted";
  EXPECT_LE(found - near, 2) << "wrong fixes accepted";
}

TEST_P(FeatureSearchDetectors, GivesUpOnATexturelessWindow) {
  const hopnav::Map& map = hopnav::test::demo_map();
  const cv::Mat flat(kWindow, kWindow, CV_8UC1, cv::Scalar(128));
  const hopnav::FeatureResult r = search(GetParam()).locate(map.grey(), flat, {400, 400}, kSearchSide);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.centre, cv::Point2d(400, 400)) << "no fix keeps the prediction";
}

TEST_P(FeatureSearchDetectors, APredictionOffTheMapIsNoFix) {
  const hopnav::Map& map = hopnav::test::demo_map();
  const cv::Mat window = map.grey()(cv::Rect(300, 300, kWindow, kWindow)).clone();
  EXPECT_FALSE(search(GetParam()).locate(map.grey(), window, {-5000, 50}, kSearchSide).accepted);
}

INSTANTIATE_TEST_SUITE_P(OrbAndSift, FeatureSearchDetectors, testing::Values("orb", "sift"));

TEST(FeatureSearch, UnknownDetectorIsNamed) {
  try {
    search("surf");
    FAIL() << "no error";
  } catch (const hopnav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'surf'"), std::string::npos);
  }
}

}  // namespace
