#pragma once
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace hopnav {
class JsonReader;

// A lat/lon box, degrees WGS84.
struct MapArea {
  double south = 0.0, west = 0.0, north = 0.0, east = 0.0;
};

// "S,W,N,E" (degrees) as a MapArea; "" gives none. Raises hopnav::Error on
// anything else (not four numbers, south >= north, west >= east, off the globe).
std::optional<MapArea> parse_map_area(const std::string& text);
std::string map_area_text(const MapArea& area);

// MapOptions::resampling's choices.
const std::vector<std::string>& map_resampling_methods();

// How the reference map is built from one or several georeferenced rasters.
struct MapOptions {
  // A map file made by `hopnav-map ingest` (or a cache file): used as it is;
  // the other options then do not apply.
  std::string file;
  // GeoTIFF/COG, JPEG2000, VRT, PNG/JPEG + world file + .prj, MBTiles,
  // GeoPackage, a folder of {z}/{x}/{y} tiles.
  std::vector<std::string> rasters;
  // Only this part of the rasters (e.g. the flight's area out of a country's
  // mosaic); none: all of them.
  std::optional<MapArea> area;
  // Pixels per metre of the map grid; 0 takes the finest input. The paper's
  // Google map was 3.15 px/m.
  double px_per_m = 0.0;
  // Input value to treat as "no data" when the file declares none (e.g. 0
  // outside the Sentinel-2 footprint); unset means every pixel is data.
  std::optional<double> nodata;
  // "auto": area average when an input is finer than the grid (no aliasing),
  // bilinear otherwise.
  std::string resampling = "auto";
  // Largest map grid to build (width x height / 10^6). A bound said up front:
  // a georeference error (a world file's pixel size off by 1000) otherwise
  // becomes an allocation of gigabytes. 300 Mpx holds a 5 km x 5 km area at the
  // paper's 3.15 px/m (250 Mpx).
  double max_megapixels = 300.0;
  // A file that keeps the built map (empty: none). When it exists and was made
  // from the same rasters (path, size, time) and options, the map is
  // memory-mapped from it in milliseconds instead of being resampled again
  // (minutes at 250 Mpx); otherwise the map is built and the file written.
  // Pages of the map are then read from disk only where something looks.
  std::string cache_file;
  // The imagery's own georeference error, 1-sigma horizontal, m: how far a
  // place on the map may lie from where it is on the ground (the source's
  // stated accuracy, or measured against surveyed points). Every fix carries
  // it in its covariance; 0 claims the map is exact.
  double georeference_sigma_m = 0.0;
  // Ground heights under the map (a DEM or DSM raster, any GDAL format and
  // CRS, metres): the localiser then takes the height above the ground as the
  // altitude input minus the terrain under the footprint, above
  // dem_altitude_zero_m. Empty: flat ground, the altitude input is the height.
  std::string dem;
  // The DEM height at which the altitude input reads 0 (for a barometer
  // zeroed at take-off: the take-off ground's height in the DEM).
  double dem_altitude_zero_m = 0.0;
  // Also keep a BGR image (when every input has colour bands): for rendering
  // simulated colour frames. Not a configuration key: the simulator sets it.
  bool colour = false;

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
