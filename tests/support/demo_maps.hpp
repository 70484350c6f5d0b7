#pragma once
// The embedded demo imagery as maps, built once per test program.
#include "hopnav/geo/map_builder.hpp"
#include "support/test_data.hpp"

namespace hopnav::test {

// The first date (2016-06-08) on its own grid.
inline const Map& demo_map() {
  static const Map map = [] {
    MapOptions o;
    o.rasters = {demo_map_raster()};
    o.nodata = 0.0;
    return build_map(o);
  }();
  return map;
}

// The second date (2016-05-29) on the first date's grid.
inline const Map& demo_world() {
  static const Map world = [] {
    MapOptions o;
    o.rasters = {demo_world_raster()};
    o.nodata = 0.0;
    return build_map_on_grid(o, demo_map().grid());
  }();
  return world;
}

}  // namespace hopnav::test
