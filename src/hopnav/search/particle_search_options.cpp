#include "hopnav/search/particle_search_options.hpp"

#include "hopnav/config/json_reader.hpp"

namespace hopnav {
namespace {
constexpr int kMaxParticles = 100000;
constexpr int kMaxSidePx = 4096;
}  // namespace

void ParticleSearchOptions::read(JsonReader& in) {
  particles = in.integer("particles", particles, 1, kMaxParticles);
  coarse_side = in.integer("coarse_side", coarse_side, 0, kMaxSidePx);
  coarse_step = in.integer("coarse_step", coarse_step, 1, kMaxSidePx);
  fine_side = in.integer("fine_side", fine_side, 0, kMaxSidePx);
  fine_step = in.integer("fine_step", fine_step, 1, kMaxSidePx);
  sigma = in.number("sigma", sigma, 1e-6, 10.0);
  distance_threshold = in.number("distance_threshold", distance_threshold, 0.0, 1.0);
  psr_exclusion_px = in.number("psr_exclusion_px", psr_exclusion_px, 0.0, kMaxSidePx);
  refine = in.choice("refine", refine, {"none", "subpixel"});
  seed = static_cast<std::uint32_t>(in.integer("seed", static_cast<int>(seed), 0, 2147483647));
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
