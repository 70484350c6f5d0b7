#pragma once
#include <string>

#include "hopnav/geo/map.hpp"

namespace hopnav {

// Writes a map's grey raster as a tiled, DEFLATE-compressed GeoTIFF in the
// map's own local projection (its grid: origin, px_per_m), with 0 as nodata
// where the map is not valid. Reading it back with build_map at the same
// px_per_m gives the same grid. Raises hopnav::Error naming the file.
void write_map_geotiff(const Map& map, const std::string& path);

}  // namespace hopnav
