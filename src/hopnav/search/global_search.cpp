#include "hopnav/search/global_search.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"
#include "hopnav/search/correlation_signal.hpp"
#include "hopnav/search/parabola.hpp"

namespace hopnav {
namespace {
// Map windows with less energy than this are flat: they are not searched.
constexpr double kMinEnergy = 1e-6;
// Automatic pyramid: halve while the map exceeds this many pixels...
constexpr double kAutoMaxCoarsePixels = 2.0e6;
// ...and while the frame stays at least this wide at the coarse level; below
// 64 px only for maps too large to correlate otherwise (the 64-px floor
// leaves more than 3 Mpx to correlate: over ~12 Mpx), where several
// candidates are refined at full resolution. An 8.2 Mpx map (Sentinel-2)
// correlated at a 48-px frame lost 7 % more fixes than at 96 px.
constexpr int kAutoMinCoarseFrame = 64;
// The frame side the automatic choices assume (the default window).
constexpr int kAutoFrame = 192;
constexpr int kAutoMinCoarseFrameLargeMap = 24;
constexpr double kLargeCoarsePixels = 3.0e6;
// Candidates refined on a large map when global.candidates is automatic.
constexpr int kLargeMapCandidates = 32;
// Candidate peaks are at least this fraction of the coarse frame apart.
constexpr double kCandidateSpacing = 0.25;
// Pixels of map read around a refinement square, so that the blur and
// derivatives of the signal see the same neighbours as on the whole map.
int signal_margin(double blur_sigma) { return static_cast<int>(std::ceil(4.0 * blur_sigma)) + 2; }

// Sub-pixel vertex of a peak of `score`, along each axis where both
// neighbours are searchable.
cv::Point2d subpixel_peak(const cv::Mat& score, const cv::Mat& searchable, cv::Point at) {
  auto v = [&](int x, int y) { return static_cast<double>(score.at<float>(y, x)); };
  auto ok = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < score.cols && y < score.rows && searchable.at<uchar>(y, x) != 0;
  };
  cv::Point2d p(at);
  if (ok(at.x - 1, at.y) && ok(at.x + 1, at.y)) {
    p.x += parabola_vertex_offset(v(at.x - 1, at.y), v(at.x, at.y), v(at.x + 1, at.y));
  }
  if (ok(at.x, at.y - 1) && ok(at.x, at.y + 1)) {
    p.y += parabola_vertex_offset(v(at.x, at.y - 1), v(at.x, at.y), v(at.x, at.y + 1));
  }
  return p;
}

int levels_above_floor(cv::Size map, int frame, int min_frame) {
  int levels = 0;
  double pixels = static_cast<double>(map.area());
  while (pixels > kAutoMaxCoarsePixels && (frame >> (levels + 1)) >= min_frame) {
    ++levels;
    pixels /= 4.0;
  }
  return levels;
}

bool is_large_map(cv::Size map, int frame) {
  const int levels = levels_above_floor(map, frame, kAutoMinCoarseFrame);
  return static_cast<double>(map.area()) / std::pow(4.0, levels) > kLargeCoarsePixels;
}

int auto_levels(cv::Size map, int frame) {
  return levels_above_floor(map, frame, is_large_map(map, frame) ? kAutoMinCoarseFrameLargeMap : kAutoMinCoarseFrame);
}

// Where the frame has data after downsampling: an uneven size loses a pixel.
cv::Mat downsample_frame(const cv::Mat& frame, int levels) {
  cv::Mat f = frame;
  for (int i = 0; i < levels; ++i) {
    cv::Mat g;
    cv::pyrDown(f, g);
    f = g;
  }
  return f;
}

}  // namespace

std::vector<cv::Mat> GlobalSearch::channels(const cv::Mat& grey, int halvings) const {
  // blur_sigma is a length on the map (full-resolution px): on a level
  // halved `halvings` times it spans that many fewer pixels. Blurring a
  // coarse level by the full-resolution sigma smoothed a 24-px frame into a
  // few blobs that correlated highly almost anywhere: on the 250 Mpx mosaic
  // the first fix's right place ranked 1,600th among the coarse peaks, and it
  // ranks first with the sigma scaled (README "Large maps").
  return correlation_channels(grey, options_.signal, options_.blur_sigma / (1 << halvings));
}

void GlobalSearch::prepare(Level& level, const cv::Mat& grey, const cv::Mat& valid, int halvings) const {
  level.size = grey.size();
  level.dft_size = {cv::getOptimalDFTSize(level.size.width), cv::getOptimalDFTSize(level.size.height)};
  cv::Mat invalid = (valid == 0) / 255;
  cv::integral(invalid, level.invalid_count, CV_64F);
  for (cv::Mat c : channels(grey, halvings)) {
    c.setTo(0, valid == 0);
    cv::Mat sum, sq;
    cv::integral(c, sum, sq, CV_64F, CV_64F);
    level.sums.push_back(sum);
    level.sum_squares.push_back(sq);
    cv::Mat padded = cv::Mat::zeros(level.dft_size, CV_32F);
    c.copyTo(padded(cv::Rect(cv::Point(0, 0), level.size)));
    cv::Mat spectrum;
    cv::dft(padded, spectrum, 0, level.size.height);
    level.spectra.push_back(spectrum);
  }
}

int GlobalSearch::levels_for(cv::Size map, const GlobalSearchOptions& options) {
  return options.pyramid_levels >= 0 ? options.pyramid_levels : auto_levels(map, kAutoFrame);
}

GlobalSearch::GlobalSearch(const cv::Mat& map_grey, const cv::Mat& map_valid, GlobalSearchOptions options,
                           const std::vector<PyramidLevel>& stored)
    : options_(std::move(options)) {
  if (map_grey.type() != CV_8UC1 || map_valid.size() != map_grey.size() || map_grey.empty()) {
    throw Error("global search: the map must be 8-bit grey with a validity mask");
  }
  // The automatic level is chosen for a typical 192 px frame; locate() uses
  // fewer halvings when a frame is smaller.
  level_ = levels_for(map_grey.size(), options_);
  map_grey_ = map_grey;
  map_valid_ = map_valid;
  full_.size = map_grey.size();
  if (level_ == 0) {
    prepare(full_, map_grey, map_valid, 0);
    return;
  }
  const PyramidLevel coarse = stored_or_halved(map_grey, map_valid, stored, level_);
  prepare(coarse_, coarse.grey, coarse.valid, level_);
}

cv::Mat GlobalSearch::inverse_energy_in(const Level& level, cv::Size window, cv::Rect out) {
  // One pass over the integral images, no whole-size temporaries: on a
  // 250 Mpx map's coarse level (4 Mpx) the temporaries of matrix expressions
  // cost more in fresh pages than the arithmetic.
  const double n = static_cast<double>(window.area());
  const int w = window.width, h = window.height;
  cv::Mat inverse(out.size(), CV_32F);
  auto box = [w, h](const cv::Mat& integral, int x, int y) {
    const double* top = integral.ptr<double>(y);
    const double* bottom = integral.ptr<double>(y + h);
    return bottom[x + w] - bottom[x] - top[x + w] + top[x];
  };
  for (int row = 0; row < out.height; ++row) {
    const int y = out.y + row;
    float* dst = inverse.ptr<float>(row);
    for (int col = 0; col < out.width; ++col) {
      const int x = out.x + col;
      if (box(level.invalid_count, x, y) >= 0.5) {
        dst[col] = 0.0f;
        continue;
      }
      double energy = 0.0;
      for (size_t c = 0; c < level.sums.size(); ++c) {
        const double s = box(level.sums[c], x, y);
        energy += box(level.sum_squares[c], x, y) - s * s / n;
      }
      dst[col] = energy > kMinEnergy ? static_cast<float>(1.0 / std::sqrt(energy)) : 0.0f;
    }
  }
  return inverse;
}

const cv::Mat& GlobalSearch::inverse_energy(Level& level, cv::Size window) {
  if (window == level.cached_window) return level.cached_inverse_energy;
  const cv::Rect out(0, 0, level.size.width - window.width + 1, level.size.height - window.height + 1);
  level.cached_inverse_energy = inverse_energy_in(level, window, out);
  level.cached_window = window;
  return level.cached_inverse_energy;
}

cv::Mat GlobalSearch::correlate(Level& level, const std::vector<cv::Mat>& frame_channels,
                                double* frame_energy) const {
  // G = sum over channels of M (.) F*; one inverse transform (it is linear).
  const cv::Size window = frame_channels.front().size();
  cv::Mat spectrum_sum;
  *frame_energy = 0.0;
  for (size_t c = 0; c < frame_channels.size(); ++c) {
    cv::Mat f = frame_channels[c] - cv::mean(frame_channels[c])[0];  // zero mean: NCC's numerator
    *frame_energy += f.dot(f);
    cv::Mat padded = cv::Mat::zeros(level.dft_size, CV_32F);
    f.copyTo(padded(cv::Rect(cv::Point(0, 0), window)));
    cv::Mat spectrum, product;
    cv::dft(padded, spectrum, 0, window.height);
    cv::mulSpectrums(level.spectra[c], spectrum, product, 0, true);
    if (spectrum_sum.empty()) spectrum_sum = product;
    else spectrum_sum += product;
  }
  cv::Mat correlation;
  cv::idft(spectrum_sum, correlation, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  return correlation;
}

std::vector<cv::Point> GlobalSearch::candidates(const cv::Mat& confidence, const cv::Mat& searchable,
                                               cv::Size window) const {
  cv::Mat open = searchable.clone();
  const int spacing = std::max(1, static_cast<int>(std::lround(kCandidateSpacing * window.width)));
  std::vector<cv::Point> out;
  const int wanted = options_.candidates > 0 ? options_.candidates
                     : is_large_map(full_.size, kAutoFrame) ? kLargeMapCandidates : 1;
  for (int i = 0; i < wanted && cv::countNonZero(open) > 0; ++i) {
    cv::Point at;
    cv::minMaxLoc(confidence, nullptr, nullptr, nullptr, &at, open);
    out.push_back(at);
    cv::circle(open, at, spacing, cv::Scalar(0), cv::FILLED);
  }
  return out;
}

cv::Point2d GlobalSearch::refine(const cv::Mat& frame_grey, cv::Point2d coarse_top_left, double* score) const {
  // The same NCC at full resolution, directly, over the square the coarse
  // pixel stands for (plus a pixel of slack each side).
  const int reach = (1 << level_) + 1;
  const cv::Size window = frame_grey.size();
  const cv::Point centre(static_cast<int>(std::lround(coarse_top_left.x * (1 << level_))),
                         static_cast<int>(std::lround(coarse_top_left.y * (1 << level_))));
  const cv::Rect full_area(0, 0, full_.size.width, full_.size.height);
  const cv::Rect region = cv::Rect(centre.x - reach, centre.y - reach, window.width + 2 * reach,
                                    window.height + 2 * reach) & full_area;
  *score = -1.0;
  if (region.width < window.width || region.height < window.height) return coarse_top_left * (1 << level_);
  // The map's signal over the region only, computed with a margin of map
  // around it so that it equals the whole map's signal there.
  const int m = signal_margin(options_.blur_sigma);
  const cv::Rect padded = cv::Rect(region.x - m, region.y - m, region.width + 2 * m, region.height + 2 * m) & full_area;
  const cv::Rect inner(region.x - padded.x, region.y - padded.y, region.width, region.height);
  Level local;
  local.size = region.size();
  const cv::Mat valid = map_valid_(region);
  cv::integral((valid == 0) / 255, local.invalid_count, CV_64F);
  std::vector<cv::Mat> map_channels;
  for (const cv::Mat& padded_channel : channels(map_grey_(padded), 0)) {
    cv::Mat c = padded_channel(inner).clone();
    c.setTo(0, valid == 0);
    cv::Mat sum, sq;
    cv::integral(c, sum, sq, CV_64F, CV_64F);
    local.sums.push_back(sum);
    local.sum_squares.push_back(sq);
    map_channels.push_back(c);
  }
  const std::vector<cv::Mat> f = channels(frame_grey, 0);
  cv::Mat numerator;
  double frame_energy = 0.0;
  for (size_t c = 0; c < f.size(); ++c) {
    cv::Mat zero_mean = f[c] - cv::mean(f[c])[0];
    frame_energy += zero_mean.dot(zero_mean);
    cv::Mat r;
    cv::matchTemplate(map_channels[c], zero_mean, r, cv::TM_CCORR);
    if (numerator.empty()) numerator = r;
    else numerator += r;
  }
  const cv::Mat inverse = inverse_energy_in(local, window, cv::Rect(0, 0, numerator.cols, numerator.rows));
  cv::Mat ncc = numerator.mul(inverse) / std::sqrt(std::max(frame_energy, kMinEnergy));
  const cv::Mat searchable = inverse > 0.0f;
  if (cv::countNonZero(searchable) == 0) return coarse_top_left * (1 << level_);
  double best = 0.0;
  cv::Point at;
  cv::minMaxLoc(ncc, nullptr, &best, nullptr, &at, searchable);
  *score = best;
  const cv::Point2d p = subpixel_peak(ncc, searchable, at);
  return p + cv::Point2d(region.tl());
}

GlobalResult GlobalSearch::locate(const cv::Mat& frame_grey, cv::Rect allowed) {
  if (frame_grey.type() != CV_8UC1 || frame_grey.empty()) {
    throw Error("global search: the frame must be 8-bit grey");
  }
  if (frame_grey.cols > full_.size.width || frame_grey.rows > full_.size.height) {
    throw Error("global search: the frame is larger than the map");
  }
  Level& level = level_ > 0 ? coarse_ : full_;
  const cv::Mat frame = level_ > 0 ? downsample_frame(frame_grey, level_) : frame_grey;
  const cv::Size window = frame.size();
  if (window.width > level.size.width || window.height > level.size.height) {
    throw Error("global search: the frame is larger than the map");
  }
  const cv::Size out(level.size.width - window.width + 1, level.size.height - window.height + 1);

  GlobalResult result;
  result.level = level_;
  double frame_energy = 0.0;
  const cv::Mat correlation = correlate(level, channels(frame, level_), &frame_energy);
  const cv::Mat& inverse = inverse_energy(level, window);
  cv::Mat searchable = inverse > 0.0f;
  if (allowed.area() > 0) {
    const double s = 1.0 / (1 << level_);
    const cv::Rect at_level(static_cast<int>(std::floor(allowed.x * s)), static_cast<int>(std::floor(allowed.y * s)),
                            static_cast<int>(std::ceil(allowed.width * s)) + 1,
                            static_cast<int>(std::ceil(allowed.height * s)) + 1);
    cv::Mat keep = cv::Mat::zeros(searchable.size(), CV_8U);
    keep(at_level & cv::Rect(0, 0, keep.cols, keep.rows)).setTo(255);
    searchable &= keep;
  }
  if (frame_energy <= 0.0 || cv::countNonZero(searchable) == 0) {
    result.confidence = cv::Mat(out, CV_32F, cv::Scalar(-1.0f));
    return result;
  }
  result.confidence = correlation(cv::Rect(cv::Point(0, 0), out)).mul(inverse) / std::sqrt(frame_energy);
  result.confidence.setTo(-1.0f, ~searchable);

  double best_score = 0.0;
  cv::Point best;
  cv::minMaxLoc(result.confidence, nullptr, &best_score, nullptr, &best, searchable);
  result.found = true;

  // PSR over the searchable positions outside the peak's exclusion disc
  // (the radius is in full-resolution pixels).
  cv::Mat sidelobe = searchable.clone();
  const int radius = static_cast<int>(std::round(options_.psr_exclusion_px / (1 << level_)));
  cv::circle(sidelobe, best, std::max(radius, 1), cv::Scalar(0), cv::FILLED);
  if (cv::countNonZero(sidelobe) >= 2) {
    cv::Scalar mean, sd;
    cv::meanStdDev(result.confidence, mean, sd, sidelobe);
    if (sd[0] > 0.0) result.psr = (best_score - mean[0]) / sd[0];
  }

  if (level_ > 0) {
    result.score = -2.0;
    for (const cv::Point& c : candidates(result.confidence, searchable, window)) {
      double score = -1.0;
      const cv::Point2d at = refine(frame_grey, cv::Point2d(c), &score);
      if (score > result.score) result.score = score, result.top_left = at;
    }
    return result;
  }
  // Full resolution: sub-pixel vertex of the peak.
  result.score = best_score;
  result.top_left = subpixel_peak(result.confidence, searchable, best);
  return result;
}

}  // namespace hopnav
