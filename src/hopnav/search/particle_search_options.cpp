#include "hopnav/search/particle_search_options.hpp"

#include "hopnav/config/json_reader.hpp"

namespace hopnav {
namespace {
constexpr int kMaxParticles = 100000;
constexpr int kMaxSidePx = 4096;
}  // namespace

void ParticleSearchOptions::read(JsonReader& in) {
  particles = in.integer("particles", particles, 1, kMaxParticles, "coarse particles drawn around the prediction (paper: N = 50)");
  coarse_side = in.integer("coarse_side", coarse_side, 0, kMaxSidePx, "side of the coarse search square, px (paper: s_c = 40)");
  coarse_step = in.integer("coarse_step", coarse_step, 1, kMaxSidePx, "grid step of the coarse particles, px (paper: Δ_c = 4)");
  fine_side = in.integer("fine_side", fine_side, 0, kMaxSidePx, "side of the fine search square, px (paper: s_f = 20)");
  fine_step = in.integer("fine_step", fine_step, 1, kMaxSidePx, "grid step of the fine particles, px (paper: Δ_f = 1)");
  sigma = in.number("sigma", sigma, 1e-6, 10.0, "width of the Gaussian particle weight on the distance d (paper: σ = 0.01)");
  distance_threshold = in.number("distance_threshold", distance_threshold, 0.0, 1.0, "a match is a fix when its minimum distance MD is at most this (paper: τ_d = 0.75)");
  psr_exclusion_px = in.number("psr_exclusion_px", psr_exclusion_px, 0.0, kMaxSidePx, "the PSR ignores particles this close to the minimum (paper: 5 px)");
  refine = in.choice("refine", refine, {"none", "subpixel"}, "subpixel: a 1-px descent and a parabola after the grid search, removing the grid's quantisation");
  seed = static_cast<std::uint32_t>(in.integer("seed", static_cast<int>(seed), 0, 2147483647, "seed of the particle draws (reproducible runs)"));
}

nlohmann::json ParticleSearchOptions::to_json() const {
  return {{"particles", particles},       {"coarse_side", coarse_side},
          {"coarse_step", coarse_step},   {"fine_side", fine_side},
          {"fine_step", fine_step},       {"sigma", sigma},
          {"distance_threshold", distance_threshold},
          {"psr_exclusion_px", psr_exclusion_px},
          {"refine", refine},             {"seed", seed}};
}

}  // namespace hopnav
