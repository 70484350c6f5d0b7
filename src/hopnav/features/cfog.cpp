#include "hopnav/features/cfog.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <opencv2/imgproc.hpp>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/core/simd_clones.hpp"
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
  orientations = in.integer("orientations", orientations, 3, 36, "unsigned gradient directions the gradient is projected on");
  sigma_px = in.number("sigma_px", sigma_px, 0.0, 10.0, "Gaussian smoothing of each plane in space, px");
  max_harmonic = in.integer("max_harmonic", max_harmonic, -1, 18, "planes kept: the cube's harmonics over the orientation cycle up to this one (1 + 2 per harmonic); -1: one plane per orientation");
  min_score = in.number("min_score", min_score, -1.0, 1.0, "similarity a match's peak needs (1: identical)");
  min_psr = in.number("min_psr", min_psr, 0.0, 1000.0, "peak-to-sidelobe ratio a match needs");
  agree_px = in.number("agree_px", agree_px, 0.0, 100.0, "a peak short of min_psr is a fix when the NCC of gradient orientation over the same square peaks within this distance of it, px; 0 = off");
  agree_min_score = in.number("agree_min_score", agree_min_score, -1.0, 1.0, "the score such a peak needs");
  agree_min_psr = in.number("agree_min_psr", agree_min_psr, 0.0, 1000.0, "... and its peak-to-sidelobe ratio");
  psr_exclusion_px = in.integer("psr_exclusion_px", psr_exclusion_px, 0, 100, "the PSR's sidelobes start this far from the peak, px");
  coarse_to_fine = in.boolean("coarse_to_fine", coarse_to_fine, "search at half resolution, then climb to the peak at full resolution (a quarter of the cost)");
  map_cache_mb = in.number("map_cache_mb", map_cache_mb, 0.0, 65536.0, "memory for the map's descriptor cube kept in tiles between local searches, MB (0: cube each searched square anew)");
  min_matched_window_px = in.integer("min_matched_window_px", min_matched_window_px, 0, 4096, "a window is matched on frame and map halved as often as it stays at least this wide, px (0: always at full resolution)");
  max_matched_pixel_m = in.number("max_matched_pixel_m", max_matched_pixel_m, 0.0, 1000.0, "... and the halved map's pixel within this size, m");
  halved_min_score = in.number("halved_min_score", halved_min_score, -1.0, 1.0, "the score a match on a halved level needs (min_score: on the map's own level)");
  global_levels_agree_px = in.number("global_levels_agree_px", global_levels_agree_px, 0.0, 100.0, "a global peak the map's own pixel refuses passes where the halved level's match passes within this distance of the own pixel's best place, map px; 0: the own pixel alone");
}

nlohmann::json CfogOptions::to_json() const {
  return {{"orientations", orientations}, {"sigma_px", sigma_px}, {"max_harmonic", max_harmonic}, {"min_score", min_score},
           {"min_psr", min_psr}, {"agree_px", agree_px}, {"agree_min_score", agree_min_score}, {"agree_min_psr", agree_min_psr}, {"psr_exclusion_px", psr_exclusion_px}, {"coarse_to_fine", coarse_to_fine}, {"map_cache_mb", map_cache_mb},
           {"min_matched_window_px", min_matched_window_px}, {"max_matched_pixel_m", max_matched_pixel_m}, {"halved_min_score", halved_min_score},
           {"global_levels_agree_px", global_levels_agree_px}};
}

int cfog_halvings(int window_px, double px_per_m, const CfogOptions& o) {
  if (o.min_matched_window_px <= 0 || px_per_m <= 0.0) return 0;
  int halvings = 0;
  // Each halving doubles the pixel: 1 / px_per_m m at the map's own level.
  while ((window_px >> (halvings + 1)) >= o.min_matched_window_px &&
         static_cast<double>(1 << (halvings + 1)) / px_per_m <= o.max_matched_pixel_m) {
    ++halvings;
  }
  return halvings;
}

int cfog_reach_px(const CfogOptions& o) { return 1 + static_cast<int>(std::ceil(kGaussianSigmas * o.sigma_px)); }

std::vector<cv::Mat> cfog_cube_within(const cv::Mat& grey, const cv::Mat& valid, const CfogOptions& o, cv::Rect area) {
  const int reach = cfog_reach_px(o);
  const cv::Rect around =
      (area + cv::Size(2 * reach, 2 * reach) - cv::Point(reach, reach)) & cv::Rect(0, 0, grey.cols, grey.rows);
  std::vector<cv::Mat> planes = cfog_cube(grey(around), o, valid.empty() ? cv::Mat() : valid(around));
  for (cv::Mat& p : planes) p = p(area - around.tl());
  return planes;
}

namespace {

// One plane of the cube as weights over the orientations' raw projections
// (only the non-zero ones: a per-orientation plane has three).
struct PlaneWeights {
  std::vector<int> orientation;
  std::vector<float> weight;
};

// The planes of the options' basis. Per orientation: [1, 2, 1] across them
// (cyclic: 0 and 180 degrees are one direction). Harmonics: the orthonormal
// real Fourier basis over the cycle of the [1, 2, 1]-smoothed projections,
// which that smoothing scales harmonic m by 0.5 + 0.5 cos(2 pi m / N).
std::vector<PlaneWeights> plane_basis(const CfogOptions& o) {
  const int n = o.orientations;
  std::vector<PlaneWeights> planes;
  if (o.max_harmonic < 0) {
    for (int k = 0; k < n; ++k) {
      planes.push_back({{(k + n - 1) % n, k, (k + 1) % n}, {0.25F, 0.5F, 0.25F}});
    }
    return planes;
  }
  const auto full_row = [n](auto weight_of) {
    PlaneWeights p;
    for (int k = 0; k < n; ++k) {
      p.orientation.push_back(k);
      p.weight.push_back(static_cast<float>(weight_of(k)));
    }
    return p;
  };
  planes.push_back(full_row([n](int) { return 1.0 / std::sqrt(n); }));
  // Harmonic N/2 (N even) is what [1, 2, 1] removes entirely: no plane.
  for (int m = 1; m <= o.max_harmonic && 2 * m < n; ++m) {
    const double smoothing = 0.5 + 0.5 * std::cos(2.0 * CV_PI * m / n);
    const double norm = std::sqrt(2.0 / n) * smoothing;
    planes.push_back(full_row([&](int k) { return norm * std::cos(2.0 * CV_PI * m * k / n); }));
    planes.push_back(full_row([&](int k) { return norm * std::sin(2.0 * CV_PI * m * k / n); }));
  }
  return planes;
}

// The gradient's unsigned projections on `orientations` directions, weighted
// into each plane of `basis`: planes[p] = sum_j weight_j |g . u_orientation_j|.
// Row by row, so that the projections of a row stay in the cache.
HOPNAV_SIMD_CLONES void project_onto_basis(const cv::Mat& gx, const cv::Mat& gy, int orientations,
                                           const std::vector<PlaneWeights>& basis, std::vector<cv::Mat>& planes) {
  const int n = orientations, cols = gx.cols;
  std::vector<float> cosines(static_cast<size_t>(n)), sines(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    cosines[static_cast<size_t>(k)] = static_cast<float>(std::cos(CV_PI * k / n));
    sines[static_cast<size_t>(k)] = static_cast<float>(std::sin(CV_PI * k / n));
  }
  std::vector<float> raw(static_cast<size_t>(n) * static_cast<size_t>(cols));
  for (int y = 0; y < gx.rows; ++y) {
    const float* row_x = gx.ptr<float>(y);
    const float* row_y = gy.ptr<float>(y);
    for (int k = 0; k < n; ++k) {
      float* r = raw.data() + static_cast<size_t>(k) * static_cast<size_t>(cols);
      const float c = cosines[static_cast<size_t>(k)], s = sines[static_cast<size_t>(k)];
      for (int x = 0; x < cols; ++x) r[x] = std::fabs(c * row_x[x] + s * row_y[x]);
    }
    for (size_t p = 0; p < basis.size(); ++p) {
      float* out = planes[p].ptr<float>(y);
      std::fill(out, out + cols, 0.0F);
      for (size_t j = 0; j < basis[p].orientation.size(); ++j) {
        const float* in = raw.data() + static_cast<size_t>(basis[p].orientation[j]) * static_cast<size_t>(cols);
        const float w = basis[p].weight[j];
        for (int x = 0; x < cols; ++x) out[x] += w * in[x];
      }
    }
  }
}

// Each pixel's vector over the planes scaled to unit length; zero where it
// is flat (below kFlatEnergy) or `usable` (8-bit, optional) is 0.
HOPNAV_SIMD_CLONES void normalise_per_pixel(std::vector<cv::Mat>& planes, const cv::Mat& usable) {
  const int rows = planes.front().rows, cols = planes.front().cols;
  std::vector<float> scale(static_cast<size_t>(cols));
  for (int y = 0; y < rows; ++y) {
    std::fill(scale.begin(), scale.end(), 0.0F);
    for (const cv::Mat& p : planes) {
      const float* v = p.ptr<float>(y);
      for (int x = 0; x < cols; ++x) scale[static_cast<size_t>(x)] += v[x] * v[x];
    }
    const uchar* ok = usable.empty() ? nullptr : usable.ptr<uchar>(y);
    for (int x = 0; x < cols; ++x) {
      const float energy = scale[static_cast<size_t>(x)];
      scale[static_cast<size_t>(x)] = energy >= kFlatEnergy && (ok == nullptr || ok[x] != 0) ? 1.0F / std::sqrt(energy) : 0.0F;
    }
    for (cv::Mat& p : planes) {
      float* v = p.ptr<float>(y);
      for (int x = 0; x < cols; ++x) v[x] *= scale[static_cast<size_t>(x)];
    }
  }
}

}  // namespace

int cfog_planes(const CfogOptions& o) { return static_cast<int>(plane_basis(o).size()); }

std::vector<cv::Mat> cfog_cube(const cv::Mat& grey, const CfogOptions& o, const cv::Mat& valid) {
  if (grey.type() != CV_8UC1) throw Error("cfog: the image must be 8-bit grey");
  cv::Mat gx, gy;
  cv::Sobel(grey, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  const std::vector<PlaneWeights> basis = plane_basis(o);
  std::vector<cv::Mat> planes(basis.size());
  for (cv::Mat& p : planes) p.create(grey.size(), CV_32F);
  // The projections and their weights across orientations row by row, then
  // the Gaussian in space: both are linear, so this order gives the same
  // cube as blurring first, with one pass over the planes instead of
  // several whole-plane temporaries.
  project_onto_basis(gx, gy, o.orientations, basis, planes);
  if (o.sigma_px > 0.0) {
    const int ksize = 2 * static_cast<int>(std::ceil(kGaussianSigmas * o.sigma_px)) + 1;
    for (cv::Mat& p : planes) cv::GaussianBlur(p, p, cv::Size(ksize, ksize), o.sigma_px);
  }
  // Pixels the Sobel kernel and the Gaussian see an invalid pixel from.
  cv::Mat usable;
  if (!valid.empty()) {
    const int reach = cfog_reach_px(o);
    cv::erode(valid, usable, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * reach + 1, 2 * reach + 1)));
  }
  // Unit length per pixel (zero where flat or unusable).
  normalise_per_pixel(planes, usable);
  return planes;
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

// Window sums of a cube over a part of it, from integral images: one per
// plane and one of the energy summed over the planes, which is all the
// windows' variance needs.
class CubeIntegrals {
 public:
  // `area`: the part of the cube the windows lie in.
  CubeIntegrals(const std::vector<cv::Mat>& cube, cv::Rect area) : origin_(area.tl()) {
    cv::Mat energy = cv::Mat::zeros(area.size(), CV_32F);
    sums_.resize(cube.size());
    for (size_t k = 0; k < cube.size(); ++k) {
      cv::integral(cube[k](area), sums_[k], CV_64F);
      cv::accumulateSquare(cube[k](area), energy);
    }
    cv::integral(energy, energy_sum_, CV_64F);
  }
  // The sum of plane k over the window at (x, y) of the whole cube.
  double plane_sum(size_t k, int x, int y, cv::Size window) const { return box(sums_[k], x, y, window); }
  // sum_k of the variance sum of plane k over the window at (x, y).
  double variance(int x, int y, cv::Size window) const {
    const double n = static_cast<double>(window.area());
    double v = box(energy_sum_, x, y, window);
    for (size_t k = 0; k < sums_.size(); ++k) {
      const double a = plane_sum(k, x, y, window);
      v -= a * a / n;
    }
    return v;
  }

 private:
  double box(const cv::Mat& integral, int x, int y, cv::Size window) const {
    const int x0 = x - origin_.x, y0 = y - origin_.y, x1 = x0 + window.width, y1 = y0 + window.height;
    return integral.at<double>(y1, x1) - integral.at<double>(y0, x1) - integral.at<double>(y1, x0) +
           integral.at<double>(y0, x0);
  }
  cv::Point origin_;
  std::vector<cv::Mat> sums_;
  cv::Mat energy_sum_;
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
  const CubeIntegrals integrals(search, cv::Rect(cv::Point(), search.front().size()));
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

// Zero-mean normalised correlation of the template at top-lefts of the
// search cube within `radius` of `centre`, computed directly (for the few
// places a climb from a coarse peak visits).
class DirectScore {
 public:
  DirectScore(const std::vector<cv::Mat>& search, const std::vector<cv::Mat>& templ, double template_variance,
              cv::Point centre, int radius)
      : search_(search),
        templ_(templ),
        size_(templ.front().size()),
        reach_(reachable(search.front().size(), size_, centre, radius)),
        integrals_(search, cv::Rect(reach_.tl(), reach_.size() + size_ - cv::Size(1, 1))),
        template_variance_(template_variance) {
    for (const cv::Mat& p : templ) template_means_.push_back(cv::mean(p)[0]);
  }
  bool inside(cv::Point p) const { return reach_.contains(p); }
  double at(cv::Point p) {
    const auto key = std::make_pair(p.x, p.y);
    if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
    // sum (t - mean t) s = sum t s - mean t * sum s: no zero-mean copy of the template.
    double c = 0.0;
    for (size_t k = 0; k < templ_.size(); ++k) {
      c += templ_[k].dot(search_[k](cv::Rect(p, size_))) - template_means_[k] * integrals_.plane_sum(k, p.x, p.y, size_);
    }
    const double v = integrals_.variance(p.x, p.y, size_);
    const double s = v > 0.0 ? c / std::sqrt(template_variance_ * v) : -1.0;
    cache_[key] = s;
    return s;
  }

 private:
  // The top-lefts within radius of centre where the template lies inside.
  static cv::Rect reachable(cv::Size search, cv::Size templ, cv::Point centre, int radius) {
    const cv::Rect all(0, 0, search.width - templ.width + 1, search.height - templ.height + 1);
    return cv::Rect(centre - cv::Point(radius, radius), cv::Size(2 * radius + 1, 2 * radius + 1)) & all;
  }
  const std::vector<cv::Mat>& search_;
  const std::vector<cv::Mat>& templ_;
  cv::Size size_;
  cv::Rect reach_;
  CubeIntegrals integrals_;
  double template_variance_;
  std::vector<double> template_means_;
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

// Whether `at` lies on the border of a surface of `size` top-lefts.
bool on_border(cv::Point at, cv::Size size) {
  return at.x <= 0 || at.y <= 0 || at.x >= size.width - 1 || at.y >= size.height - 1;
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
    m.on_edge = on_border(at, score.size());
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
  cv::Point best(std::min(2 * at.x, ss.width - ts.width), std::min(2 * at.y, ss.height - ts.height));
  // The climb and the neighbours of where it ends stay this close to its start.
  DirectScore fine(search, templ, template_variance, best, kMaxClimbSteps + 1);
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
  m.on_edge = on_border(best, ss - ts + cv::Size(1, 1));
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
