#include "hopnav/search/global_search.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
// Gradients weaker than this (grey levels per px) carry no direction.
constexpr float kMinGradient = 1.0f;

double parabola_offset(double left, double centre, double right) {
  const double curvature = left - 2.0 * centre + right;
  if (curvature >= 0.0) return 0.0;  // a maximum needs negative curvature
  return std::clamp(0.5 * (left - right) / curvature, -0.5, 0.5);
}

// Sum over the w x h box with top-left (x, y) from an integral image.
inline double box(const cv::Mat& integral, int x, int y, int w, int h) {
  return integral.at<double>(y + h, x + w) - integral.at<double>(y, x + w) -
         integral.at<double>(y + h, x) + integral.at<double>(y, x);
}
}  // namespace

std::vector<cv::Mat> GlobalSearch::channels(const cv::Mat& grey) const {
  cv::Mat f;
  grey.convertTo(f, CV_32F);
  if (options_.blur_sigma > 0.0) cv::GaussianBlur(f, f, cv::Size(), options_.blur_sigma);
  if (options_.signal == "grey") return {f};
  cv::Mat gx, gy, mag;
  cv::Sobel(f, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(f, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  cv::magnitude(gx, gy, mag);
  if (options_.signal == "gradient") return {mag};
  cv::Mat strong = mag >= kMinGradient;
  cv::Mat safe = cv::max(mag, kMinGradient);
  cv::Mat ux = gx / safe, uy = gy / safe;
  ux.setTo(0, ~strong);
  uy.setTo(0, ~strong);
  if (options_.signal == "orientation") return {ux, uy};
  // Doubled angle: cos 2t = ux^2 - uy^2, sin 2t = 2 ux uy.
  return {ux.mul(ux) - uy.mul(uy), 2.0f * ux.mul(uy)};
}

GlobalSearch::GlobalSearch(const cv::Mat& map_grey, const cv::Mat& map_valid,
                           GlobalSearchOptions options)
    : options_(std::move(options)), map_size_(map_grey.size()) {
  if (map_grey.type() != CV_8UC1 || map_valid.size() != map_grey.size()) {
    throw Error("global search: the map must be 8-bit grey with a validity mask");
  }
  dft_size_ = {cv::getOptimalDFTSize(map_size_.width), cv::getOptimalDFTSize(map_size_.height)};
  cv::Mat invalid = (map_valid == 0) / 255;
  cv::integral(invalid, invalid_count_, CV_64F);
  for (cv::Mat c : channels(map_grey)) {
    c.setTo(0, map_valid == 0);
    cv::Mat sum, sq;
    cv::integral(c, sum, sq, CV_64F, CV_64F);
    map_sum_.push_back(sum);
    map_sum_squares_.push_back(sq);
    cv::Mat padded = cv::Mat::zeros(dft_size_, CV_32F);
    c.copyTo(padded(cv::Rect(cv::Point(0, 0), map_size_)));
    cv::Mat spectrum;
    cv::dft(padded, spectrum, 0, map_size_.height);
    map_spectra_.push_back(spectrum);
  }
}

GlobalResult GlobalSearch::locate(const cv::Mat& frame_grey) const {
  if (frame_grey.type() != CV_8UC1 || frame_grey.empty()) {
    throw Error("global search: the frame must be 8-bit grey");
  }
  if (frame_grey.cols > map_size_.width || frame_grey.rows > map_size_.height) {
    throw Error("global search: the frame is larger than the map");
  }
  const int w = frame_grey.cols, h = frame_grey.rows;
  const double n = static_cast<double>(w) * h;
  const int out_w = map_size_.width - w + 1, out_h = map_size_.height - h + 1;

  // Numerator: sum over channels of correlation(map, zero-mean frame).
  cv::Mat correlation = cv::Mat::zeros(dft_size_, CV_32F);
  double frame_energy = 0.0;
  const std::vector<cv::Mat> frame_channels = channels(frame_grey);
  for (size_t c = 0; c < frame_channels.size(); ++c) {
    cv::Mat f = frame_channels[c] - cv::mean(frame_channels[c])[0];
    frame_energy += f.dot(f);
    cv::Mat padded = cv::Mat::zeros(dft_size_, CV_32F);
    f.copyTo(padded(cv::Rect(0, 0, w, h)));
    cv::Mat spectrum, product, corr;
    cv::dft(padded, spectrum, 0, h);
    cv::mulSpectrums(map_spectra_[c], spectrum, product, 0, true);  // G = M (.) F*
    cv::idft(product, corr, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
    correlation += corr;
  }

  GlobalResult result;
  result.confidence = cv::Mat(out_h, out_w, CV_32F, cv::Scalar(-1.0f));
  cv::Point best(-1, -1);
  float best_score = -2.0f;
  for (int y = 0; y < out_h; ++y) {
    const float* num = correlation.ptr<float>(y);
    float* conf = result.confidence.ptr<float>(y);
    for (int x = 0; x < out_w; ++x) {
      if (box(invalid_count_, x, y, w, h) > 0.0) continue;
      double map_energy = 0.0;
      for (size_t c = 0; c < map_sum_.size(); ++c) {
        const double s = box(map_sum_[c], x, y, w, h);
        map_energy += box(map_sum_squares_[c], x, y, w, h) - s * s / n;
      }
      const double denom = std::sqrt(std::max(map_energy, 0.0) * frame_energy);
      conf[x] = denom > 0.0 ? static_cast<float>(num[x] / denom) : 0.0f;
      if (conf[x] > best_score) best_score = conf[x], best = {x, y};
    }
  }
  if (best.x < 0) return result;

  result.found = true;
  result.score = best_score;
  const cv::Mat& conf = result.confidence;
  auto at = [&](int x, int y) { return static_cast<double>(conf.at<float>(y, x)); };
  result.top_left = cv::Point2d(best);
  if (best.x > 0 && best.x + 1 < out_w && at(best.x - 1, best.y) > -1.0 && at(best.x + 1, best.y) > -1.0) {
    result.top_left.x += parabola_offset(at(best.x - 1, best.y), best_score, at(best.x + 1, best.y));
  }
  if (best.y > 0 && best.y + 1 < out_h && at(best.x, best.y - 1) > -1.0 && at(best.x, best.y + 1) > -1.0) {
    result.top_left.y += parabola_offset(at(best.x, best.y - 1), best_score, at(best.x, best.y + 1));
  }

  double sum = 0.0, sum2 = 0.0, count = 0.0;
  const double r2 = options_.psr_exclusion_px * options_.psr_exclusion_px;
  for (int y = 0; y < out_h; ++y) {
    const float* row = conf.ptr<float>(y);
    for (int x = 0; x < out_w; ++x) {
      if (row[x] <= -1.0f) continue;
      const double dx = x - best.x, dy = y - best.y;
      if (dx * dx + dy * dy <= r2) continue;
      sum += row[x], sum2 += static_cast<double>(row[x]) * row[x], count += 1.0;
    }
  }
  if (count >= 2.0) {
    const double mean = sum / count;
    const double sd = std::sqrt(std::max(0.0, sum2 / count - mean * mean));
    if (sd > 0.0) result.psr = (best_score - mean) / sd;
  }
  return result;
}

}  // namespace hopnav
