#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace hopnav {
class JsonReader;

// The paper's particle-filter coarse-to-fine search; defaults are its values.
struct ParticleSearchOptions {
  int particles = 50;              // N (paper: must be > 40)
  int coarse_side = 40;            // s_c, px (paper: must be > 35)
  int coarse_step = 4;             // Delta_c, px
  int fine_side = 20;              // s_f, px
  int fine_step = 1;               // Delta_f, px; every node of the fine square is evaluated
  double sigma = 0.01;             // Gaussian of the particle weight
  double distance_threshold = 0.75;  // tau_d, on the normalised distance (descriptor_distance.hpp)
  double psr_exclusion_px = 5.0;   // PSR ignores particles this close to the minimum
  // "none": the paper's weighted mean. "subpixel": from the winning node a
  // descent on the 1-px grid to the local minimum of d, then a parabola
  // through the distances beside it along each axis gives a sub-pixel position.
  std::string refine = "none";
  std::uint32_t seed = 1;          // particle draws are reproducible

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
