#pragma once
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <vector>

namespace hopnav {
class JsonReader;

// A dense oriented-gradient channel descriptor of the CFOG class (Ye et al.
// 2019, "Fast and robust matching for multimodal remote sensing image
// registration"): every pixel holds the gradient's projection on each of
// `orientations` unsigned directions (|g . u_k|, so that contrast reversed
// between seasons or sensors scores alike), smoothed in space by a Gaussian
// and across orientations by [1, 2, 1], then normalised to unit length per
// pixel. Two images of one place from different dates share the shape of
// their edges far more than their grey levels or block histograms.
struct CfogOptions {
  int orientations = 9;
  double sigma_px = 0.8;    // Gaussian in space
  // The planes the cube is kept and matched in. -1: one per orientation, as
  // made. m >= 0: the cube's harmonics over the orientation cycle up to m
  // (its discrete Fourier series across the planes, orthonormal: 1 plane for
  // the mean, 2 for each harmonic). Every score is a sum over the planes
  // that an orthonormal change of basis leaves as it is, and the cube holds
  // almost nothing above its second harmonic: |cos| has harmonics 2/(4n^2-1)
  // of its mean and [1, 2, 1] keeps 0.5 + 0.5 cos(2 pi n / N) of each, so with
  // 9 orientations harmonics 3 and 4 hold 0.02 % of a pixel's energy and 2
  // holds 0.7 %. Dropping them is what makes a match cheap: 5 planes
  // instead of 9 to blur, correlate and keep in the map's cache.
  int max_harmonic = 2;
  // A match needs a correlation peak at least this high (1: identical cubes)
  // and this many standard deviations above the rest of the search square.
  // Measured on second-date crops (hop-bench-accuracy --matcher cfog, 200
  // crops each of LEVIR, Sentinel-2, Puerto Rico): searches that cannot hold
  // the truth peak at PSR 2.5-3.8 (5-95 %) and score <= 0.055 (95 %), right
  // ones at PSR 5.5 and score 0.11 (medians, LEVIR); with both tests 0.5 %,
  // 0.5 % and 3 % of the wrong searches pass, 28 %, 83 % and (Puerto Rico's
  // 17-px date shift aside) 35 % of the right ones.
  double min_score = 0.06;
  double min_psr = 4.0;
  // A peak that scores but is not distinct enough by itself is a fix when
  // a second descriptor, the NCC of gradient orientation (unit gradient
  // vectors, 2-px blur) over the same square, peaks within agree_px of it
  // and not on the square's edge, and CFOG's peak has at least
  // agree_min_score and agree_min_psr. Measured by hop-bench-accuracy
  // --matcher cfog with and without it (100 second-date crops, ±15 px off,
  // each LEVIR pair and Sentinel-2 at 96 and 192 px; docs/evaluation.md):
  // LEVIR searches fixed within 3 px 36.8 -> 41.4 %, Sentinel-2 83 -> 84 %;
  // searches that cannot hold the truth (120 px off) passed 0.9 -> 1.1 % on
  // LEVIR, 0 -> 0 % on Sentinel-2 (with border peaks refused). Right peaks it rescues have PSR 2.2-4.0,
  // the wrong ones that agree 2.3-3.6, half of them below 3.
  // 0: off.
  double agree_px = 1.5;
  double agree_min_score = 0.06;
  double agree_min_psr = 3.0;
  int psr_exclusion_px = 3;  // the PSR's sidelobes start this far from the peak
  // Search the square at half resolution first, then climb to the peak at
  // full resolution (a quarter of the cost); false: the full square at full
  // resolution.
  bool coarse_to_fine = true;
  // The localiser keeps the map's cube in tiles of this much memory at most
  // (features/cfog_map_cache.hpp) instead of cubing each searched square
  // anew; 0: cube each square. A search square touches up to nine 128-px
  // tiles (0.3 MB each in 5 planes), so less than ~3 MB thrashes.
  double map_cache_mb = 128.0;
  // A window is matched on the frame and map halved as often as it keeps at
  // least min_matched_window_px across and the map's pixel stays within
  // max_matched_pixel_m: across dates what changes is the finest detail
  // (single crowns, shadows, cars), what the dates share is larger (fields,
  // roads, the woodland's edges). On the five LEVIR pairs' second-date crops
  // (0.5 m), 96 m windows matched at 1 m instead of 0.5 m: right peaks' PSR
  // (medians) 4.2 -> 6.8, 3.5 -> 4.4, 8.5 -> 11.6, 4.4 -> 7.9, 4.4 -> 6.6;
  // on Sentinel-2 (10 m) halving only coarsened the fix (docs/evaluation.md).
  // A halving is also a quarter of the match's work. 0: full resolution.
  int min_matched_window_px = 96;
  double max_matched_pixel_m = 1.0;
  // The score a match on a halved level needs (min_score is the map's own
  // level's). Without the finest detail, which decorrelates across dates,
  // right and wrong places both score higher: on the LEVIR crops' 96 m
  // windows at 1 m, searches that cannot hold the truth passed 8 of 500 at
  // 0.06 and 1 at 0.09 with the same right fixes, but rendered frames (noise,
  // blur, gain) score lower than crops, and on levir-2date 0.09 refused a
  // third more frames (failures 44 -> 63 %, RMSE 2.8 -> 5.3 m) for wrong
  // fixes 0.1 -> 0.0 % (docs/evaluation.md): the same floor as the map's own.
  double halved_min_score = 0.06;
  // A global peak is verified on the map's own pixel (a halved level lets
  // more look-alikes through where the square may not hold the truth at
  // all). Where the own pixel's best place there fails its test but the
  // matched level's match passes and lies within this many map px of it,
  // the peak passes: the levels see different detail (the finest decorrelates
  // across dates, the coarser repeats), so a look-alike seldom peaks at one
  // place on both. 0: the own pixel alone. On levir-2date: 5.3 -> 2.8 m,
  // failures 61 -> 45 % (docs/evaluation.md).
  double global_levels_agree_px = 3.0;

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

// How many planes a cube of these options has (see max_harmonic).
int cfog_planes(const CfogOptions& options);

// The descriptor cube of an 8-bit grey image: cfog_planes() CV_32F planes of
// its size. Pixels where `valid` (8-bit, optional) is 0, or next to one, are
// zero in every plane: a frame's or map's edge is not an edge of the ground.
std::vector<cv::Mat> cfog_cube(const cv::Mat& grey, const CfogOptions& options, const cv::Mat& valid = cv::Mat());

// How far past a pixel the cube's value depends on the image (Sobel and
// Gaussian supports): a cut-out needs this border to equal the whole's.
int cfog_reach_px(const CfogOptions& options);

// How often a window `window_px` wide on a map of `px_per_m` is halved
// before it is matched (min_matched_window_px, max_matched_pixel_m).
int cfog_halvings(int window_px, double px_per_m, const CfogOptions& options);

// The cube over `area` of a larger image (planes of area's size, views into
// a cube of area and cfog_reach_px around it, as far as the image goes):
// equal there to the whole image's cube, for the price of the area's.
std::vector<cv::Mat> cfog_cube_within(const cv::Mat& grey, const cv::Mat& valid, const CfogOptions& options,
                                      cv::Rect area);

struct CfogMatch {
  bool found = false;       // the search square had a peak
  cv::Point2d top_left;     // sub-pixel, in the searched cube's pixels
  double score = -1.0;      // zero-mean normalised correlation of the cubes at the peak, in [-1, 1]
  double psr = 0.0;         // (peak - mean) / std of the rest of the square
  // The peak lies on the border of the places searched: the best place may
  // lie beyond the square (or beyond the map, where a square is cut by its
  // edge), and the parabola has no neighbour on one side.
  bool on_edge = false;
  // Of top_left, px^2 (x right, y down): the peak's noise precision,
  // search/peak_covariance.hpp. Zero when not found.
  cv::Matx22d covariance_px2 = cv::Matx22d::zeros();
};

// Where the template cube (a window) fits best in the larger search cube:
// the zero-mean normalised correlation summed over planes (in the frequency
// domain, spectra summed over planes), coarse to fine if so configured, a
// parabola through the peak's neighbours for the sub-pixel place and their
// curvature for its covariance. The PSR is the searched surface's (the
// half-resolution one when coarse to fine).
CfogMatch cfog_match(const std::vector<cv::Mat>& search, const std::vector<cv::Mat>& templ,
                     const CfogOptions& options);

}  // namespace hopnav
