#include "hopnav/motion/lucas_kanade.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

namespace hopnav {
namespace {
constexpr int kLanes = 4;  // cv::v_float32x4: SSE2 on every x86-64, NEON on ARM
// cv::calcOpticalFlowPyrLK's rejections in our units (intensity, pixels).
// It holds a window's values at 32x and its Scharr derivatives (32x the
// gradient) and scales their products by 2^-20, so its default
// minEigThreshold 1e-4 on the smaller eigenvalue per pixel is 1e-4 * 1024
// here, and its FLT_EPSILON floor on the determinant is FLT_EPSILON * 1024^2.
constexpr double kMinEigenPerPixel = 1e-4 * 1024.0;
constexpr double kMinDeterminant = 1.1920929e-07 * 1024.0 * 1024.0;
// A step that undoes the previous one to within this (level px) is an
// oscillation: the middle is taken and the level ends (as OpenCV does).
constexpr float kOscillationPx = 0.01f;
constexpr float kScharrNorm = 1.0f / 32.0f;  // Scharr (3, 10, 3) x central difference: 32x the gradient

int round_up(int n, int m) { return (n + m - 1) / m * m; }

// The border a level needs for a window whose corner OpenCV would still
// accept (up to a window outside the image), its grid's one-pixel ring and
// the lanes read past the window's last column.
int border_for(int window_px) { return round_up(window_px, kLanes) + 2 * kLanes; }

// The window's layout: `size` square, rows of `stride` floats (a multiple of
// the lanes; the columns past `size` are masked out of every sum); the
// derivative grid under it has rows of `grid_stride` (one column more, rounded up).
struct Layout {
  int size, stride, grid_stride;
  std::vector<float> mask;  // 1 for the window's columns, 0 past them
  explicit Layout(int window) : size(window), stride(round_up(window, kLanes)), grid_stride(stride + kLanes) {
    mask.assign(static_cast<size_t>(stride), 0.0f);
    std::fill(mask.begin(), mask.begin() + size, 1.0f);
  }
};

struct Bilinear {
  cv::v_float32x4 w00, w01, w10, w11;
  Bilinear(float ax, float ay)
      : w00(cv::v_setall_f32((1 - ax) * (1 - ay))), w01(cv::v_setall_f32(ax * (1 - ay))),
        w10(cv::v_setall_f32((1 - ax) * ay)), w11(cv::v_setall_f32(ax * ay)) {}
  cv::v_float32x4 at(const float* row, const float* below) const {
    return cv::v_load(row) * w00 + cv::v_load(row + 1) * w01 + cv::v_load(below) * w10 + cv::v_load(below + 1) * w11;
  }
};

const float* pixel(const LkPyramid& p, int level, int x, int y) {
  return p.padded(level).ptr<float>(y + p.border()) + x + p.border();
}

// The template's window at one level: its values and gradients at the
// point, the structure tensor they make, and the Scharr derivatives on the
// integer grid under it (one more row and column) they are sampled from.
struct Template {
  std::vector<float> value, gx, gy, grid_dx, grid_dy, inside;
  double a11 = 0, a12 = 0, a22 = 0;

  explicit Template(const Layout& l)
      : value(static_cast<size_t>(l.size * l.stride)), gx(value.size()), gy(value.size()),
        grid_dx(static_cast<size_t>((l.size + 1) * l.grid_stride)), grid_dy(grid_dx.size()),
        inside(static_cast<size_t>(l.grid_stride)) {}

  // corner: the window's top-left corner in level pixels. False: too flat to track.
  bool sample(const LkPyramid& from, int level, cv::Point2f corner, const Layout& l) {
    const int ix = static_cast<int>(std::floor(corner.x)), iy = static_cast<int>(std::floor(corner.y));
    const cv::Size size = from.size(level);
    // The derivatives on the pixels under the window, zero outside the image:
    // OpenCV's derivative images have a zero border while the values are
    // reflected, so a window at the edge is matched on its part inside (with
    // reflected derivatives LEVIR's low flight drifted 3.28 m instead of 2.84).
    for (int c = 0; c < l.grid_stride; ++c) {
      inside[static_cast<size_t>(c)] = ix + c >= 0 && ix + c <= size.width - 1 ? kScharrNorm : 0.0f;
    }
    const cv::v_float32x4 three = cv::v_setall_f32(3.0f), ten = cv::v_setall_f32(10.0f), none = cv::v_setzero_f32();
    for (int r = 0; r < l.size + 1; ++r) {
      const bool row_inside = iy + r >= 0 && iy + r <= size.height - 1;
      const float* up = pixel(from, level, ix - 1, iy + r - 1);
      const float* mid = pixel(from, level, ix - 1, iy + r);
      const float* down = pixel(from, level, ix - 1, iy + r + 1);
      const size_t o = static_cast<size_t>(r * l.grid_stride);
      for (int c = 0; c < l.grid_stride; c += kLanes) {
        const cv::v_float32x4 m = row_inside ? cv::v_load(&inside[static_cast<size_t>(c)]) : none;
        const cv::v_float32x4 dx = ((cv::v_load(up + c + 2) - cv::v_load(up + c)) * three +
                                    (cv::v_load(mid + c + 2) - cv::v_load(mid + c)) * ten +
                                    (cv::v_load(down + c + 2) - cv::v_load(down + c)) * three) * m;
        const cv::v_float32x4 dy = ((cv::v_load(down + c) - cv::v_load(up + c)) * three +
                                    (cv::v_load(down + c + 1) - cv::v_load(up + c + 1)) * ten +
                                    (cv::v_load(down + c + 2) - cv::v_load(up + c + 2)) * three) * m;
        cv::v_store(&grid_dx[o + c], dx);
        cv::v_store(&grid_dy[o + c], dy);
      }
    }
    // Values and derivatives at the point, bilinear; the columns past the
    // window masked out of every sum.
    const Bilinear w(corner.x - static_cast<float>(ix), corner.y - static_cast<float>(iy));
    cv::v_float32x4 s11 = cv::v_setzero_f32(), s12 = s11, s22 = s11;
    for (int r = 0; r < l.size; ++r) {
      const float* row = pixel(from, level, ix, iy + r);
      const float* below = pixel(from, level, ix, iy + r + 1);
      const float* dx_row = &grid_dx[static_cast<size_t>(r * l.grid_stride)];
      const float* dy_row = &grid_dy[static_cast<size_t>(r * l.grid_stride)];
      const size_t o = static_cast<size_t>(r * l.stride);
      for (int c = 0; c < l.stride; c += kLanes) {
        const cv::v_float32x4 m = cv::v_load(&l.mask[static_cast<size_t>(c)]);
        const cv::v_float32x4 dx = w.at(dx_row + c, dx_row + l.grid_stride + c) * m;
        const cv::v_float32x4 dy = w.at(dy_row + c, dy_row + l.grid_stride + c) * m;
        cv::v_store(&value[o + c], w.at(row + c, below + c));
        cv::v_store(&gx[o + c], dx);
        cv::v_store(&gy[o + c], dy);
        s11 = cv::v_muladd(dx, dx, s11);
        s12 = cv::v_muladd(dx, dy, s12);
        s22 = cv::v_muladd(dy, dy, s22);
      }
    }
    a11 = cv::v_reduce_sum(s11), a12 = cv::v_reduce_sum(s12), a22 = cv::v_reduce_sum(s22);
    const double min_eigen = (a11 + a22 - std::sqrt((a11 - a22) * (a11 - a22) + 4.0 * a12 * a12)) / 2.0;
    return min_eigen / (l.size * l.size) >= kMinEigenPerPixel && determinant() >= kMinDeterminant;
  }
  double determinant() const { return a11 * a22 - a12 * a12; }

  // The mismatch image x gradient over the window at `corner` in `to`.
  void mismatch(const LkPyramid& to, int level, cv::Point2f corner, const Layout& l, double& b1, double& b2) const {
    const int ix = static_cast<int>(std::floor(corner.x)), iy = static_cast<int>(std::floor(corner.y));
    const Bilinear w(corner.x - static_cast<float>(ix), corner.y - static_cast<float>(iy));
    cv::v_float32x4 s1 = cv::v_setzero_f32(), s2 = s1;
    for (int r = 0; r < l.size; ++r) {
      const float* row = pixel(to, level, ix, iy + r);
      const float* below = pixel(to, level, ix, iy + r + 1);
      const size_t o = static_cast<size_t>(r * l.stride);
      for (int c = 0; c < l.stride; c += kLanes) {
        const cv::v_float32x4 diff = w.at(row + c, below + c) - cv::v_load(&value[o + c]);
        s1 = cv::v_muladd(diff, cv::v_load(&gx[o + c]), s1);
        s2 = cv::v_muladd(diff, cv::v_load(&gy[o + c]), s2);
      }
    }
    b1 = cv::v_reduce_sum(s1), b2 = cv::v_reduce_sum(s2);
  }
};

// A window (its top-left corner) wholly outside the level, as OpenCV tests
// its floor; compared in float, so a NaN or huge guess is outside too and
// never becomes a pixel index.
bool outside(cv::Point2f corner, cv::Size size, int window) {
  const auto w = static_cast<float>(window);
  return !(corner.x >= -w && corner.x < static_cast<float>(size.width) && corner.y >= -w &&
           corner.y < static_cast<float>(size.height));
}
}  // namespace

void LkPyramid::build(const cv::Mat& grey, int levels, int window_px) {
  CV_Assert(grey.type() == CV_8UC1);
  border_ = border_for(window_px);
  sizes_.assign(1, grey.size());
  // As cv::buildOpticalFlowPyramid: no level smaller than the window.
  for (cv::Size s = grey.size(); static_cast<int>(sizes_.size()) <= levels;) {
    s = cv::Size((s.width + 1) / 2, (s.height + 1) / 2);
    if (s.width <= window_px || s.height <= window_px) break;
    sizes_.push_back(s);
  }
  // Resized, not rebuilt: each level's buffers stay from frame to frame.
  padded_.resize(sizes_.size());
  bytes_.resize(sizes_.size());
  for (size_t k = 0; k < sizes_.size(); ++k) {
    if (k > 0) cv::pyrDown(k == 1 ? grey : bytes_[k - 1], bytes_[k], sizes_[k]);
    const cv::Mat& level = k == 0 ? grey : bytes_[k];
    cv::copyMakeBorder(level, bordered_, border_, border_, border_, border_, cv::BORDER_REFLECT_101);
    bordered_.convertTo(padded_[k], CV_32F);
  }
}

void track_lucas_kanade(const LkPyramid& from, const LkPyramid& to, const std::vector<cv::Point2f>& points,
                        std::vector<cv::Point2f>& at, std::vector<uchar>& ok, int levels, const LkOptions& options) {
  CV_Assert(at.size() == points.size());
  CV_Assert(from.border() == to.border() && from.border() >= border_for(options.window_px));
  const int top = std::min({levels, from.levels(), to.levels()});
  const Layout layout(options.window_px);
  const float half = static_cast<float>(options.window_px - 1) / 2.0f;
  const cv::Point2f half_window(half, half);
  const auto epsilon2 = static_cast<float>(options.epsilon_px * options.epsilon_px);
  Template t(layout);
  ok.assign(points.size(), 1);
  for (size_t i = 0; i < points.size(); ++i) {
    cv::Point2f guess = at[i];  // level-0 pixels, then each level's estimate carried down
    for (int level = top; level >= 0; --level) {
      const float scale = 1.0f / static_cast<float>(1 << level);
      if (level < top) guess *= 2.0f;
      else guess *= scale;
      const cv::Point2f corner = points[i] * scale - half_window;
      // A window wholly outside the level, or too flat to track: skipped,
      // and the point fails if this is the finest level.
      if (outside(corner, from.size(level), options.window_px) || !t.sample(from, level, corner, layout)) {
        if (level == 0) ok[i] = 0;
        continue;
      }
      const double inverse = 1.0 / t.determinant();
      cv::Point2f next = guess - half_window, previous_step(0, 0);
      for (int j = 0; j < options.max_iterations; ++j) {
        if (outside(next, to.size(level), options.window_px)) {
          if (level == 0) ok[i] = 0;
          break;
        }
        double b1 = 0, b2 = 0;
        t.mismatch(to, level, next, layout, b1, b2);
        const cv::Point2f step(static_cast<float>((t.a12 * b2 - t.a22 * b1) * inverse),
                               static_cast<float>((t.a12 * b1 - t.a11 * b2) * inverse));
        next += step;
        guess = next + half_window;
        if (step.dot(step) <= epsilon2) break;
        if (j > 0 && std::abs(step.x + previous_step.x) < kOscillationPx &&
            std::abs(step.y + previous_step.y) < kOscillationPx) {
          guess -= step * 0.5f;
          break;
        }
        previous_step = step;
      }
    }
    at[i] = guess;
  }
}

}  // namespace hopnav
