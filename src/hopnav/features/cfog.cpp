#include "hopnav/features/cfog.hpp"

#include <cmath>
#include <map>
#include <utility>
#include <opencv2/imgproc.hpp>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/search/parabola.hpp"
#include "hopnav/search/peak_covariance.hpp"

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
  coarse_to_fine = in.boolean("coarse_to_fine", coarse_to_fine, "search at half resolution, then climb to the peak at full resolution (a quarter of the cost)");
}

nlohmann::json CfogOptions::to_json() const {
  return {{"orientations", orientations}, {"sigma_px", sigma_px}, {"min_score", min_score},
          {"min_psr", min_psr}, {"psr_exclusion_px", psr_exclusion_px}, {"coarse_to_fine", coarse_to_fine}};
}

int cfog_reach_px(const CfogOptions& o) { return 1 + static_cast<int>(std::ceil(kGaussianSigmas * o.sigma_px)); }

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
    const int reach = cfog_reach_px(o);
    cv::Mat invalid;
    cv::erode(valid, invalid, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * reach + 1, 2 * reach + 1)));
    inverse_norm.setTo(0, invalid == 0);
  }
  for (cv::Mat& p : smoothed) p = p.mul(inverse_norm);
  return smoothed;
}

namespace {

// sum_k of the correlation of search plane k with template plane k, its
// mean removed, at every top-left where the template lies inside: one
// forward DFT per plane of each side and one inverse for all (the spectra
// are summed), where matchTemplate would take an inverse per plane.
cv::Mat summed_correlation(const std::vector<cv::Mat>& search, const std::vector<cv::Mat>& templ) {
  const cv::Size ss = search.front().size(), ts = templ.front().size();
  const cv::Size n(cv::getOptimalDFTSize(ss.width), cv::getOptimalDFTSize(ss.height));
  cv::Mat padded(n, CV_32F), spectrum_a, spectrum_b, product, sum;
  for (size_t k = 0; k < search.size(); ++k) {
    padded.setTo(0);
    search[k].copyTo(padded(cv::Rect(cv::Point(), ss)));
    cv::dft(padded, spectrum_a, 0, ss.height);
    padded.setTo(0);
    cv::subtract(templ[k], cv::mean(templ[k]), padded(cv::Rect(cv::Point(), ts)));
    cv::dft(padded, spectrum_b, 0, ts.height);
    cv::mulSpectrums(spectrum_a, spectrum_b, product, 0, true);
    if (sum.empty()) {
      sum = product.clone();  // the next product is written into `product`
    } else {
      sum += product;
    }
  }
  cv::Mat out;
  cv::idft(sum, out, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  return out(cv::Rect(0, 0, ss.width - ts.width + 1, ss.height - ts.height + 1)).clone();
}

// Per-plane integral images of a cube, for window sums and variances.
struct CubeIntegrals {
  std::vector<cv::Mat> sum, sum_sq;
  explicit CubeIntegrals(const std::vector<cv::Mat>& cube) {
    for (const cv::Mat& p : cube) {
      sum.emplace_back();
      sum_sq.emplace_back();
      cv::integral(p, sum.back(), sum_sq.back(), CV_64F, CV_64F);
    }
  }
  // sum_k of the variance sum of plane k over the w x h window at (x, y).
  double variance(int x, int y, cv::Size window) const {
    const int x1 = x + window.width, y1 = y + window.height;
    const double n = static_cast<double>(window.area());
    double v = 0.0;
    for (size_t k = 0; k < sum.size(); ++k) {
      const cv::Mat& s1 = sum[k];
      const cv::Mat& s2 = sum_sq[k];
      const double a = s1.at<double>(y1, x1) - s1.at<double>(y, x1) - s1.at<double>(y1, x) + s1.at<double>(y, x);
      const double b = s2.at<double>(y1, x1) - s2.at<double>(y, x1) - s2.at<double>(y1, x) + s2.at<double>(y, x);
      v += b - a * a / n;
    }
    return v;
  }
};

double template_variance_of(const std::vector<cv::Mat>& templ) {
  double v = 0.0;
  const double n = static_cast<double>(templ.front().total());
  for (const cv::Mat& p : templ) {
    const double mean = cv::mean(p)[0];
    v += p.dot(p) - n * mean * mean;
  }
  return v;
}

// The zero-mean normalised correlation surface (-1 where the window is flat).
cv::Mat score_surface(const std::vector<cv::Mat>& search, const std::vector<cv::Mat>& templ, double template_variance) {
  const cv::Mat correlation = summed_correlation(search, templ);
  const CubeIntegrals integrals(search);
  const cv::Size ts = templ.front().size();
  cv::Mat score(correlation.size(), CV_32F);
  for (int y = 0; y < score.rows; ++y) {
    for (int x = 0; x < score.cols; ++x) {
      const double v = integrals.variance(x, y, ts);
      score.at<float>(y, x) =
          v > 0.0 ? static_cast<float>(correlation.at<float>(y, x) / std::sqrt(template_variance * v)) : -1.0F;
    }
  }
  return score;
}

// PSR of a surface's peak at `at`: against the rest outside +-exclusion.
double psr_of(const cv::Mat& score, cv::Point at, int exclusion) {
  cv::Mat mask = cv::Mat::ones(score.size(), CV_8U);
  cv::rectangle(mask, cv::Point(at.x - exclusion, at.y - exclusion), cv::Point(at.x + exclusion, at.y + exclusion),
                cv::Scalar(0), cv::FILLED);
  if (cv::countNonZero(mask) < 2) return 0.0;
  cv::Scalar mean, sd;
  cv::meanStdDev(score, mean, sd, mask);
  return sd[0] > 0.0 ? (score.at<float>(at) - mean[0]) / sd[0] : 0.0;
}

// The integer peak of a surface and its sub-pixel place (parabola per axis).
cv::Point2d subpixel_peak(const cv::Mat& score, cv::Point at) {
  const double peak = score.at<float>(at);
  cv::Point2d sub(at.x, at.y);
  if (at.x > 0 && at.x + 1 < score.cols) {
    sub.x += parabola_vertex_offset(score.at<float>(at.y, at.x - 1), peak, score.at<float>(at.y, at.x + 1));
  }
  if (at.y > 0 && at.y + 1 < score.rows) {
    sub.y += parabola_vertex_offset(score.at<float>(at.y - 1, at.x), peak, score.at<float>(at.y + 1, at.x));
  }
  return sub;
}

std::vector<cv::Mat> halved(const std::vector<cv::Mat>& cube) {
  std::vector<cv::Mat> out;
  for (const cv::Mat& p : cube) {
    out.emplace_back();
    cv::resize(p, out.back(), cv::Size(p.cols / 2, p.rows / 2), 0, 0, cv::INTER_AREA);
  }
  return out;
}

// Zero-mean normalised correlation of the template at one top-left of the
// search cube, computed directly (for a few places around a coarse peak).
class DirectScore {
 public:
  DirectScore(const std::vector<cv::Mat>& search, const std::vector<cv::Mat>& templ, double template_variance)
      : search_(search), integrals_(search), template_variance_(template_variance) {
    for (const cv::Mat& p : templ) {
      zero_mean_.emplace_back();
      cv::subtract(p, cv::mean(p), zero_mean_.back());
    }
    size_ = templ.front().size();
    limit_ = cv::Size(search.front().cols - size_.width, search.front().rows - size_.height);
  }
  bool inside(cv::Point p) const { return p.x >= 0 && p.y >= 0 && p.x <= limit_.width && p.y <= limit_.height; }
  double at(cv::Point p) {
    const auto key = std::make_pair(p.x, p.y);
    if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
    double c = 0.0;
    for (size_t k = 0; k < zero_mean_.size(); ++k) c += zero_mean_[k].dot(search_[k](cv::Rect(p, size_)));
    const double v = integrals_.variance(p.x, p.y, size_);
    const double s = v > 0.0 ? c / std::sqrt(template_variance_ * v) : -1.0;
    cache_[key] = s;
    return s;
  }

 private:
  const std::vector<cv::Mat>& search_;
  CubeIntegrals integrals_;
  double template_variance_;
  std::vector<cv::Mat> zero_mean_;
  cv::Size size_, limit_;
  std::map<std::pair<int, int>, double> cache_;
};

// A direction the peak does not fix may be anywhere in the searched square.
double widest_variance_px2(cv::Size search, cv::Size templ) {
  const double half = std::max(search.width - templ.width, search.height - templ.height) / 2.0 + 1.0;
  return half * half;
}

// The covariance of a peak at `at` of a surface read by `value` (the peak's
// own value outside it), for a template of `templ` in a search of `search`.
template <typename Value>
cv::Matx22d peak_covariance_at(cv::Point at, Value value, cv::Size templ, cv::Size search) {
  PeakNeighbourhood around;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) around.at(dx, dy) = value(at + cv::Point(dx, dy));
  }
  return peak_covariance_px2(around, templ.area(), widest_variance_px2(search, templ));
}

// A template this small is matched at full resolution only.
constexpr int kMinHalvedTemplate = 32;
// Steps of the full-resolution climb from the coarse peak (each one pixel).
constexpr int kMaxClimbSteps = 4;

}  // namespace

CfogMatch cfog_match(const std::vector<cv::Mat>& search, const std::vector<cv::Mat>& templ, const CfogOptions& o) {
  CfogMatch m;
  if (search.empty() || search.size() != templ.size()) throw Error("cfog: cubes of different depth");
  const cv::Size ts = templ.front().size(), ss = search.front().size();
  if (ts.width > ss.width || ts.height > ss.height) return m;
  // Zero-mean normalised correlation summed over the planes: the cube is
  // non-negative and of unit length per pixel, so raw correlation is high
  // everywhere and says little.
  const double template_variance = template_variance_of(templ);
  if (template_variance <= 0.0) return m;  // a blank window matches nothing
  if (!o.coarse_to_fine || std::min(ts.width, ts.height) < 2 * kMinHalvedTemplate) {
    const cv::Mat score = score_surface(search, templ, template_variance);
    double peak = 0.0;
    cv::Point at;
    cv::minMaxLoc(score, nullptr, &peak, nullptr, &at);
    m.found = true;
    m.score = peak;
    m.top_left = subpixel_peak(score, at);
    m.psr = psr_of(score, at, o.psr_exclusion_px);
    const cv::Rect surface(0, 0, score.cols, score.rows);
    m.covariance_px2 = peak_covariance_at(
        at, [&](cv::Point p) { return surface.contains(p) ? score.at<float>(p) : peak; }, ts, ss);
    return m;
  }
  // Coarse to fine: the whole square at half resolution (a quarter of the
  // work; its PSR judges the peak's distinctness), then a climb on the full
  // resolution from the coarse peak to the local maximum, whose 3 x 3
  // neighbourhood gives the sub-pixel place and whose score is the match's.
  const std::vector<cv::Mat> search_half = halved(search), templ_half = halved(templ);
  const double half_variance = template_variance_of(templ_half);
  if (half_variance <= 0.0) return m;
  const cv::Mat coarse = score_surface(search_half, templ_half, half_variance);
  cv::Point at;
  cv::minMaxLoc(coarse, nullptr, nullptr, nullptr, &at);
  m.psr = psr_of(coarse, at, std::max(1, o.psr_exclusion_px / 2));
  DirectScore fine(search, templ, template_variance);
  cv::Point best(std::min(2 * at.x, ss.width - ts.width), std::min(2 * at.y, ss.height - ts.height));
  for (int step = 0; step < kMaxClimbSteps; ++step) {
    cv::Point next = best;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const cv::Point p = best + cv::Point(dx, dy);
        if (fine.inside(p) && fine.at(p) > fine.at(next)) next = p;
      }
    }
    if (next == best) break;
    best = next;
  }
  m.found = true;
  m.score = fine.at(best);
  cv::Point2d sub(best.x, best.y);
  const auto axis = [&](cv::Point before, cv::Point after) {
    return fine.inside(before) && fine.inside(after) ? parabola_vertex_offset(fine.at(before), m.score, fine.at(after))
                                                     : 0.0;
  };
  sub.x += axis(best - cv::Point(1, 0), best + cv::Point(1, 0));
  sub.y += axis(best - cv::Point(0, 1), best + cv::Point(0, 1));
  m.top_left = sub;
  m.covariance_px2 = peak_covariance_at(
      best, [&](cv::Point p) { return fine.inside(p) ? fine.at(p) : m.score; }, ts, ss);
  return m;
}

}  // namespace hopnav
