#pragma once
#include <opencv2/core.hpp>
#include <vector>

namespace hopnav {

// A map halved `halvings` times for the global search's coarse level.
struct PyramidLevel {
  int halvings = 0;
  cv::Mat grey;   // CV_8UC1
  cv::Mat valid;  // CV_8UC1, 255 where every pixel it summarises had data
};

// One halving: the grey by cv::pyrDown (5 x 5 Gaussian, then every second
// pixel) and the validity kept only where the whole 5 x 5 support was valid.
// Rows [out_first, out_first + out_rows) of the halved image, from rows
// [in_first, in_first + grey.rows) of the image, which has `in_height` rows:
// the input must hold the output rows' support (2 rows of context on each
// side, and at least 2 more where it is cut, away from the image's edge) for
// the rows to equal those of the whole image halved at once. This is what
// lets a map file's levels be made strip by strip.
void halve_map_rows(const cv::Mat& grey, const cv::Mat& valid, int in_first, int in_height, int out_first,
                    int out_rows, cv::Mat& grey_out, cv::Mat& valid_out);

// The input rows [first, end) that halve_map_rows needs for output rows
// [out_first, out_first + out_rows) of an image of `in_height` rows.
cv::Range halving_support(int out_first, int out_rows, int in_height);

// The whole image halved `halvings` times (halve_map_rows on all rows).
PyramidLevel halve_map(const cv::Mat& grey, const cv::Mat& valid, int halvings);

// The level of `halvings` among `stored` (a map file's own levels, which
// spare reading the whole map to make them), else the map halved.
PyramidLevel stored_or_halved(const cv::Mat& grey, const cv::Mat& valid, const std::vector<PyramidLevel>& stored,
                              int halvings);

}  // namespace hopnav
