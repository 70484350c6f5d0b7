#pragma once
#include <string>
#include <vector>

#include "hopnav/geo/map.hpp"
#include "hopnav/geo/map_options.hpp"

namespace hopnav {

// Mosaics options.rasters onto one local metric grid that covers them all
// (see MapGrid) and converts to 8-bit grey. Where inputs overlap the first one
// listed wins. Raises hopnav::Error naming the file on any bad input.
Map build_map(const MapOptions& options);

// The same, onto a given grid: used to cut "other date" imagery exactly on the
// grid of a reference map. Pixels no input covers are marked invalid.
Map build_map_on_grid(const MapOptions& options, const MapGrid& grid);

// The finest resolution among the inputs, in px per metre of `grid`'s projection.
double finest_input_px_per_m(const MapOptions& options, const MapGrid& grid);

// The same projection, origin and extent at another resolution.
MapGrid rescaled_grid(const MapGrid& grid, double px_per_m);

}  // namespace hopnav
