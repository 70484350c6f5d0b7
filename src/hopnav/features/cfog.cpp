#include "hopnav/features/cfog.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/search/parabola.hpp"

namespace hopnav {
namespace {
// Unit length needs some gradient: below this (grey levels per px, squared)
// a pixel is flat and its cube entry stays 0 rather than amplified noise.
constexpr float kFlatEnergy = 1e-4F;
// Gaussian support, in sigmas.
constexpr double kGaussianSigmas = 3.0;
}  // namespace

void CfogOptions::read(JsonReader& in) {
  orientations = in.integer("orientations", orientations, 3, 36, "unsigned gradient directions, one plane each");
  sigma_px = in.number("sigma_px", sigma_px, 0.0, 10.0, "Gaussian smoothing of each plane in space, px");
  min_score = in.number("min_score", min_score, -1.0, 1.0, "similarity a match's peak needs (1: identical)");
  min_psr = in.number("min_psr", min_psr, 0.0, 1000.0, "peak-to-sidelobe ratio a match needs");
  psr_exclusion_px = in.integer("psr_exclusion_px", psr_exclusion_px, 0, 100, "the PSR's sidelobes start this far from the peak, px");
}

nlohmann::json CfogOptions::to_json() const {
  return {{"orientations", orientations}, {"sigma_px", sigma_px}, {"min_score", min_score},
          {"min_psr", min_psr}, {"psr_exclusion_px", psr_exclusion_px}};
}

std::vector<cv::Mat> cfog_cube(const cv::Mat& grey, const CfogOptions& o, const cv::Mat& valid) {
  if (grey.type() != CV_8UC1) throw Error("cfog: the image must be 8-bit grey");
  cv::Mat gx, gy;
  cv::Sobel(grey, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  const int n = o.orientations;
  std::vector<cv::Mat> planes(static_cast<size_t>(n));
  const int ksize = 2 * static_cast<int>(std::ceil(kGaussianSigmas * o.sigma_px)) + 1;
  for (int k = 0; k < n; ++k) {
    const double angle = CV_PI * k / n;
    cv::Mat p = std::cos(angle) * gx + std::sin(angle) * gy;
    p = cv::abs(p);
    if (o.sigma_px > 0.0) cv::GaussianBlur(p, p, cv::Size(ksize, ksize), o.sigma_px);
    planes[static_cast<size_t>(k)] = p;
  }
  // [1, 2, 1] across orientations, cyclic (0 and 180 degrees are one direction).
  std::vector<cv::Mat> smoothed(static_cast<size_t>(n));
  cv::Mat energy = cv::Mat::zeros(grey.size(), CV_32F);
  for (int k = 0; k < n; ++k) {
    const cv::Mat& before = planes[static_cast<size_t>((k + n - 1) % n)];
    const cv::Mat& after = planes[static_cast<size_t>((k + 1) % n)];
    smoothed[static_cast<size_t>(k)] = 0.25 * before + 0.5 * planes[static_cast<size_t>(k)] + 0.25 * after;
    cv::accumulateSquare(smoothed[static_cast<size_t>(k)], energy);
  }
  cv::Mat inverse_norm;
  cv::sqrt(cv::max(energy, kFlatEnergy), inverse_norm);
  cv::divide(1.0, inverse_norm, inverse_norm);
  inverse_norm.setTo(0, energy < kFlatEnergy);
  if (!valid.empty()) {
    // The Sobel kernel and the Gaussian reach this far past an invalid pixel.
    const int reach = 1 + ksize / 2;
    cv::Mat invalid;
    cv::erode(valid, invalid, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * reach + 1, 2 * reach + 1)));
    inverse_norm.setTo(0, invalid == 0);
  }
  for (cv::Mat& p : smoothed) p = p.mul(inverse_norm);
  return smoothed;
}

CfogMatch cfog_match(const std::vector<cv::Mat>& search, const std::vector<cv::Mat>& templ, const CfogOptions& o) {
  CfogMatch m;
  if (search.empty() || search.size() != templ.size()) throw Error("cfog: cubes of different depth");
  const cv::Size ts = templ.front().size(), ss = search.front().size();
  if (ts.width > ss.width || ts.height > ss.height) return m;
  // Zero-mean correlation summed over the planes (TM_CCOEFF), over the
  // variance of both cubes: the cube is non-negative and of unit length per
  // pixel, so raw correlation is high everywhere and says little.
  cv::Mat correlation, plane;
  double template_variance = 0.0;
  const double n = static_cast<double>(ts.area());
  cv::Mat window_variance = cv::Mat::zeros(ss.height - ts.height + 1, ss.width - ts.width + 1, CV_64F);
  cv::Mat sum, sum_sq;
  for (size_t k = 0; k < search.size(); ++k) {
    cv::matchTemplate(search[k], templ[k], plane, cv::TM_CCOEFF);
    if (correlation.empty()) {
      correlation = plane.clone();
    } else {
      correlation += plane;
    }
    const cv::Scalar mean = cv::mean(templ[k]);
    template_variance += templ[k].dot(templ[k]) - n * mean[0] * mean[0];
    cv::integral(search[k], sum, sum_sq, CV_64F, CV_64F);
    for (int y = 0; y < window_variance.rows; ++y) {
      for (int x = 0; x < window_variance.cols; ++x) {
        const int x1 = x + ts.width, y1 = y + ts.height;
        const double s1 = sum.at<double>(y1, x1) - sum.at<double>(y, x1) - sum.at<double>(y1, x) + sum.at<double>(y, x);
        const double s2 = sum_sq.at<double>(y1, x1) - sum_sq.at<double>(y, x1) - sum_sq.at<double>(y1, x) +
                          sum_sq.at<double>(y, x);
        window_variance.at<double>(y, x) += s2 - s1 * s1 / n;
      }
    }
  }
  if (template_variance <= 0.0) return m;  // a blank window matches nothing
  cv::Mat score(correlation.size(), CV_32F);
  for (int y = 0; y < score.rows; ++y) {
    for (int x = 0; x < score.cols; ++x) {
      const double v = window_variance.at<double>(y, x);
      score.at<float>(y, x) =
          v > 0.0 ? static_cast<float>(correlation.at<float>(y, x) / std::sqrt(template_variance * v)) : -1.0F;
    }
  }
  double peak = 0.0;
  cv::Point at;
  cv::minMaxLoc(score, nullptr, &peak, nullptr, &at);
  m.found = true;
  m.score = peak;
  cv::Point2d sub(at.x, at.y);
  if (at.x > 0 && at.x + 1 < score.cols) {
    sub.x += parabola_vertex_offset(score.at<float>(at.y, at.x - 1), peak, score.at<float>(at.y, at.x + 1));
  }
  if (at.y > 0 && at.y + 1 < score.rows) {
    sub.y += parabola_vertex_offset(score.at<float>(at.y - 1, at.x), peak, score.at<float>(at.y + 1, at.x));
  }
  m.top_left = sub;
  // Sidelobes: the square outside the peak's neighbourhood.
  cv::Mat mask = cv::Mat::ones(score.size(), CV_8U);
  const int r = o.psr_exclusion_px;
  cv::rectangle(mask, cv::Point(at.x - r, at.y - r), cv::Point(at.x + r, at.y + r), cv::Scalar(0), cv::FILLED);
  cv::Scalar mean, sd;
  if (cv::countNonZero(mask) >= 2) {
    cv::meanStdDev(score, mean, sd, mask);
    m.psr = sd[0] > 0.0 ? (peak - mean[0]) / sd[0] : 0.0;
  }
  return m;
}

}  // namespace hopnav
