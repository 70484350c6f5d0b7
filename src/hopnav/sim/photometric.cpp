#include "hopnav/sim/photometric.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace hopnav {

PhotometricModel::PhotometricModel(const NoiseOptions& noise, double start_s, double end_s,
                                   std::mt19937_64& rng)
    : noise_(noise), start_(start_s) {
  const int boundaries = static_cast<int>(std::ceil((end_s - start_s) / noise.segment_s)) + 2;
  std::uniform_real_distribution<double> gain(noise.gain[0], noise.gain[1]);
  std::uniform_real_distribution<double> gamma(noise.gamma[0], noise.gamma[1]);
  std::uniform_real_distribution<double> shift(1.0 - noise.colour_shift, 1.0 + noise.colour_shift);
  for (int i = 0; i < boundaries; ++i) {
    gains_.push_back(noise.gain[0] == noise.gain[1] ? noise.gain[0] : gain(rng));
    gammas_.push_back(noise.gamma[0] == noise.gamma[1] ? noise.gamma[0] : gamma(rng));
    for (auto& c : channel_gains_) c.push_back(noise.colour_shift > 0.0 ? shift(rng) : 1.0);
  }
  if (noise.exposure_step_ev > 0.0 && noise.exposure_step_interval_s > 0.0) {
    // Auto-exposure steps at Poisson times, each up or down one step, kept
    // within kMaxExposureSteps of the start (the scene's brightness does not
    // run away).
    constexpr int kMaxExposureSteps = 2;
    std::exponential_distribution<double> wait(1.0 / noise.exposure_step_interval_s);
    std::bernoulli_distribution up(0.5);
    int level = 0;
    for (double t = start_s + wait(rng); t < end_s; t += wait(rng)) {
      level += (up(rng) ? 1 : -1);
      if (std::abs(level) > kMaxExposureSteps) level -= 2 * (level > 0 ? 1 : -1);
      exposure_steps_.push_back({t, std::pow(2.0, level * noise.exposure_step_ev)});
    }
  }
}

double PhotometricModel::exposure_at(double t) const {
  double factor = 1.0;
  for (const auto& step : exposure_steps_) {
    if (step.first > t) break;
    factor = step.second;
  }
  return factor;
}

double PhotometricModel::interpolate(const std::vector<double>& values, double t) const {
  const double u = std::max(0.0, (t - start_) / noise_.segment_s);
  const size_t i = std::min(static_cast<size_t>(u), values.size() - 2);
  const double f = std::min(1.0, u - static_cast<double>(i));
  return values[i] * (1.0 - f) + values[i + 1] * f;
}

double PhotometricModel::gain_at(double t) const { return interpolate(gains_, t); }
double PhotometricModel::gamma_at(double t) const { return interpolate(gammas_, t); }
cv::Scalar PhotometricModel::colour_gains_at(double t) const {
  return {interpolate(channel_gains_[0], t), interpolate(channel_gains_[1], t), interpolate(channel_gains_[2], t)};
}

cv::Mat PhotometricModel::apply(const cv::Mat& frame, double t, std::mt19937_64& rng) const {
  // Gain, gamma and colour gains act on each grey level alike: one lookup
  // table per channel, 8-bit in, float out.
  const double gamma = gamma_at(t), gain = gain_at(t) * exposure_at(t);
  const cv::Scalar channel = frame.channels() == 3 ? colour_gains_at(t) : cv::Scalar::all(1.0);
  cv::Mat lut(1, 256, CV_MAKETYPE(CV_32F, frame.channels()));
  for (int v = 0; v < 256; ++v) {
    const double level = gain * std::pow(v / 255.0, gamma);
    for (int c = 0; c < frame.channels(); ++c) {
      lut.ptr<float>(0)[v * frame.channels() + c] = static_cast<float>(level * channel[c]);
    }
  }
  cv::Mat f;
  cv::LUT(frame, lut, f);
  if (noise_.vignetting > 0.0) {
    // Brightness falls with the squared distance from the centre, by
    // `vignetting` at the corners.
    const double cx = (f.cols - 1) / 2.0, cy = (f.rows - 1) / 2.0, r2max = cx * cx + cy * cy;
    cv::Mat falloff(f.size(), CV_32F);
    for (int y = 0; y < f.rows; ++y) {
      float* row = falloff.ptr<float>(y);
      for (int x = 0; x < f.cols; ++x) {
        const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r2max;
        row[x] = static_cast<float>(1.0 - noise_.vignetting * r2);
      }
    }
    if (f.channels() == 3) cv::cvtColor(falloff, falloff, cv::COLOR_GRAY2BGR);
    f = f.mul(falloff);
  }
  if (noise_.blur_px > 0.0) cv::GaussianBlur(f, f, cv::Size(), noise_.blur_px);
  if (noise_.image_sigma > 0.0) {
    // cv::RNG fills the image fast; its seed comes from the scenario's
    // generator, so the noise stays reproducible.
    cv::RNG pixel_rng(rng());
    cv::Mat n(f.size(), f.type());
    pixel_rng.fill(n, cv::RNG::NORMAL, 0.0, noise_.image_sigma / 255.0);
    f += n;
  }
  cv::Mat out;
  f.convertTo(out, CV_MAKETYPE(CV_8U, f.channels()), 255.0);
  if (noise_.jpeg_quality > 0) {
    std::vector<uchar> bytes;
    cv::imencode(".jpg", out, bytes, {cv::IMWRITE_JPEG_QUALITY, noise_.jpeg_quality});
    out = cv::imdecode(bytes, out.channels() == 3 ? cv::IMREAD_COLOR : cv::IMREAD_GRAYSCALE);
  }
  return out;
}

}  // namespace hopnav
