#include "hopnav/sim/motion_blur.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace hopnav {
namespace {
constexpr double kNoBlurPx = 0.5;
// Kernel samples per pixel of motion, so that a line's weight spreads evenly.
constexpr int kSamplesPerPx = 4;
}  // namespace

cv::Mat motion_blur(const cv::Mat& frame, cv::Point2d motion_px) {
  const double length = std::hypot(motion_px.x, motion_px.y);
  if (length < kNoBlurPx) return frame.clone();
  const int half = static_cast<int>(std::ceil(length / 2.0)) + 1;
  cv::Mat kernel(2 * half + 1, 2 * half + 1, CV_32F, cv::Scalar(0));
  const int samples = std::max(2, static_cast<int>(std::ceil(length * kSamplesPerPx)));
  for (int i = 0; i < samples; ++i) {
    // Evenly along the motion, centred: bilinear weights into the kernel.
    const double f = static_cast<double>(i) / (samples - 1) - 0.5;
    const double x = half + f * motion_px.x, y = half + f * motion_px.y;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    kernel.at<float>(y0, x0) += static_cast<float>((1 - fx) * (1 - fy));
    kernel.at<float>(y0, x0 + 1) += static_cast<float>(fx * (1 - fy));
    kernel.at<float>(y0 + 1, x0) += static_cast<float>((1 - fx) * fy);
    kernel.at<float>(y0 + 1, x0 + 1) += static_cast<float>(fx * fy);
  }
  kernel /= cv::sum(kernel)[0];
  cv::Mat out;
  cv::filter2D(frame, out, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace hopnav
