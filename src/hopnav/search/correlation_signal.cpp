#include "hopnav/search/correlation_signal.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
// Gradient magnitude (grey levels per px) below which a pixel has no
// direction worth comparing: its orientation channels are zero.
constexpr float kMinGradient = 1.0f;
}  // namespace

const std::vector<std::string>& correlation_signal_names() {
  static const std::vector<std::string> names = {"grey", "gradient", "orientation", "orientation2"};
  return names;
}

std::vector<cv::Mat> correlation_channels(const cv::Mat& grey, const std::string& signal, double blur_sigma) {
  const auto& names = correlation_signal_names();
  if (std::find(names.begin(), names.end(), signal) == names.end()) {
    throw Error("correlation signal '" + signal + "' unknown (grey, gradient, orientation, orientation2)");
  }
  cv::Mat f;
  grey.convertTo(f, CV_32F);
  if (blur_sigma > 0.0) cv::GaussianBlur(f, f, cv::Size(), blur_sigma);
  if (signal == "grey") return {f};
  cv::Mat gx, gy, mag;
  cv::Sobel(f, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(f, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  cv::magnitude(gx, gy, mag);
  if (signal == "gradient") return {mag};
  cv::Mat strong = mag >= kMinGradient;
  cv::Mat safe = cv::max(mag, kMinGradient);
  cv::Mat ux = gx / safe, uy = gy / safe;
  ux.setTo(0, ~strong);
  uy.setTo(0, ~strong);
  if (signal == "orientation") return {ux, uy};
  // Doubled angle: cos 2t = ux^2 - uy^2, sin 2t = 2 ux uy.
  return {ux.mul(ux) - uy.mul(uy), 2.0f * ux.mul(uy)};
}

cv::Mat correlation_image(const cv::Mat& grey, const std::string& signal, double blur_sigma) {
  cv::Mat merged;
  cv::merge(correlation_channels(grey, signal, blur_sigma), merged);
  return merged;
}

}  // namespace hopnav
