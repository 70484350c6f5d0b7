#pragma once
#include <opencv2/core.hpp>
#include <random>
#include <utility>
#include <vector>

#include "hopnav/sim/scenario.hpp"

namespace hopnav {

// Photometric change and sensor effects of the simulated camera, in order:
// gain (times the auto-exposure's steps), gamma and (on colour frames) a per-channel colour shift, all drawn
// per segment of noise.segment_s seconds and drifting linearly between
// segments; vignetting; blur; Gaussian noise; JPEG.
class PhotometricModel {
 public:
  PhotometricModel(const NoiseOptions& noise, double start_s, double end_s, std::mt19937_64& rng);

  // `frame`: 8-bit grey or BGR; `t` seconds; rng supplies the pixel noise.
  cv::Mat apply(const cv::Mat& frame, double t, std::mt19937_64& rng) const;

  double gain_at(double t) const;
  double gamma_at(double t) const;
  cv::Scalar colour_gains_at(double t) const;  // (b, g, r)
  // The auto-exposure's factor on the gain at t (1 before its first step).
  double exposure_at(double t) const;
  const std::vector<std::pair<double, double>>& exposure_steps() const { return exposure_steps_; }

 private:
  double interpolate(const std::vector<double>& values, double t) const;

  NoiseOptions noise_;
  double start_;
  std::vector<double> gains_, gammas_;  // one per segment boundary
  std::vector<double> channel_gains_[3];
  std::vector<std::pair<double, double>> exposure_steps_;  // (time, factor from then on)
};

}  // namespace hopnav
