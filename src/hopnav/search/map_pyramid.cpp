#include "hopnav/search/map_pyramid.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
// cv::pyrDown's kernel reaches this many input rows either side of 2 y.
constexpr int kKernelReach = 2;
// Rows a cut input needs beyond the support: pyrDown and erode treat the
// cut as an image edge (reflection, or a valid outside) within this reach.
constexpr int kCutMargin = 2;
}  // namespace

cv::Range halving_support(int out_first, int out_rows, int in_height) {
  const int reach = kKernelReach + kCutMargin;
  // An even first row keeps pyrDown's phase: its output row j is input row 2 j.
  const int first = std::max(0, 2 * out_first - reach);
  const int end = std::min(in_height, 2 * (out_first + out_rows) + reach);
  return {first, end};
}

void halve_map_rows(const cv::Mat& grey, const cv::Mat& valid, int in_first, int in_height, int out_first,
                    int out_rows, cv::Mat& grey_out, cv::Mat& valid_out) {
  const cv::Range need = halving_support(out_first, out_rows, in_height);
  if (in_first % 2 != 0 || in_first > need.start || in_first + grey.rows < need.end || valid.size() != grey.size()) {
    throw Error("map pyramid: the rows given do not hold the halved rows' support");
  }
  const int width = (grey.cols + 1) / 2;
  const int skip = out_first - in_first / 2;  // output rows of the strip before the ones asked
  cv::Mat halved;
  cv::pyrDown(grey, halved, cv::Size(width, (grey.rows + 1) / 2));
  // pyrDown of a strip ending at the image's last row sizes its output as the
  // whole image's does; one ending inside it has an even row count.
  grey_out = halved.rowRange(skip, skip + out_rows).clone();
  cv::Mat usable;
  if (cv::countNonZero(valid) == static_cast<int>(valid.total())) {
    valid_out = cv::Mat(out_rows, width, CV_8U, cv::Scalar(255));  // erosion keeps an all-valid strip so
    return;
  }
  cv::erode(valid, usable, cv::Mat::ones(2 * kKernelReach + 1, 2 * kKernelReach + 1, CV_8U));
  valid_out.create(out_rows, width, CV_8U);
  for (int y = 0; y < out_rows; ++y) {
    const uchar* src = usable.ptr<uchar>(std::min(2 * (out_first + y), in_height - 1) - in_first);
    uchar* dst = valid_out.ptr<uchar>(y);
    for (int x = 0; x < width; ++x) dst[x] = src[std::min(2 * x, grey.cols - 1)];
  }
}

PyramidLevel halve_map(const cv::Mat& grey, const cv::Mat& valid, int halvings) {
  PyramidLevel level{0, grey, valid};
  for (int i = 0; i < halvings; ++i) {
    cv::Mat g, v;
    halve_map_rows(level.grey, level.valid, 0, level.grey.rows, 0, (level.grey.rows + 1) / 2, g, v);
    level = {i + 1, g, v};
  }
  return level;
}

PyramidLevel stored_or_halved(const cv::Mat& grey, const cv::Mat& valid, const std::vector<PyramidLevel>& stored,
                              int halvings) {
  const auto at =
      std::find_if(stored.begin(), stored.end(), [&](const PyramidLevel& l) { return l.halvings == halvings; });
  return at != stored.end() ? *at : halve_map(grey, valid, halvings);
}

}  // namespace hopnav
