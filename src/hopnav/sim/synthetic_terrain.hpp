#pragma once
#include <random>

#include "hopnav/geo/terrain.hpp"
#include "hopnav/sim/scenario.hpp"

namespace hopnav {

// Synthetic relief on `grid` (documented as synthetic wherever it is used):
// fractional Brownian terrain made of octaves of smoothed noise, from hills of
// options.wavelength_m down to the grid's cells, each octave's amplitude
// falling as wavelength^hurst, scaled so the heights span [0, relief_m].
Terrain synthetic_terrain(const MapGrid& grid, const TerrainOptions& options, std::mt19937_64& rng);

}  // namespace hopnav
