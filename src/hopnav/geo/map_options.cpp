#include "hopnav/geo/map_options.hpp"

#include <sstream>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"

namespace hopnav {

const std::vector<std::string>& map_resampling_methods() {
  static const std::vector<std::string> methods = {"auto", "nearest", "bilinear", "cubic", "average"};
  return methods;
}

std::string map_area_text(const MapArea& a) {
  std::ostringstream s;
  s.precision(10);
  s << a.south << "," << a.west << "," << a.north << "," << a.east;
  return s.str();
}

std::optional<MapArea> parse_map_area(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::istringstream in(text);
  double v[4] = {};
  char comma = ',';
  for (int i = 0; i < 4; ++i) {
    if (i > 0 && (!(in >> comma) || comma != ',')) break;
    if (!(in >> v[i])) {
      throw Error("map: area '" + text + "' must be four numbers S,W,N,E (degrees)");
    }
  }
  std::string rest;
  if (in >> rest) throw Error("map: area '" + text + "' must be four numbers S,W,N,E (degrees)");
  const MapArea a{v[0], v[1], v[2], v[3]};
  if (!(a.south >= -90.0 && a.north <= 90.0 && a.south < a.north && a.west >= -180.0 && a.east <= 180.0 &&
        a.west < a.east)) {
    throw Error("map: area '" + text + "' is empty or off the globe (S < N in [-90, 90], W < E in [-180, 180])");
  }
  return a;
}

void MapOptions::read(JsonReader& in) {
  file = in.text("file", file, "a map file made by hopnav-map ingest, used as it is (rasters and the options below then do not apply); path relative to the config file");
  rasters = in.texts("rasters", rasters, "the map imagery: GeoTIFF/COG, JPEG2000, VRT, PNG/JPEG with world file and .prj, MBTiles, GeoPackage, a folder of {z}/{x}/{y} tiles; paths relative to the config file; several are mosaicked, finest first");
  px_per_m = in.number("px_per_m", px_per_m, 0.0, 1000.0, "grid resolution of the map; 0 = the finest input's (paper: 3.15 px/m)");
  nodata = in.optional_number("nodata", nodata, -1.0e12, 1.0e12, "input value meaning \"no data\" when a file declares none; null = none");
  resampling = in.choice("resampling", resampling, map_resampling_methods(), "onto the map grid: auto = area average where the input is finer, else bilinear");
  max_megapixels = in.number("max_megapixels", max_megapixels, 0.001, 2000.0, "largest map grid built; a bigger one (a wrong world file, a px_per_m far finer than the imagery) is an error before anything is allocated");
  georeference_sigma_m = in.number("georeference_sigma_m", georeference_sigma_m, 0.0, 1e5, "the imagery's own horizontal georeference error, 1-sigma, m; every fix's covariance includes it (0 = the map is exact)");
  area = parse_map_area(in.text("area", area ? map_area_text(*area) : "", "only this part of the rasters, \"S,W,N,E\" in degrees; empty = all of them"));
  dem = in.text("dem", dem, "ground heights under the map (DEM/DSM raster, any GDAL format, metres); the height above ground is then the altitude input minus the terrain under the footprint; empty = flat ground; path relative to the config file");
  dem_altitude_zero_m = in.number("dem_altitude_zero_m", dem_altitude_zero_m, -1e4, 1e5, "the DEM height at which the altitude input reads 0 (a barometer zeroed at take-off: the take-off ground's height)");
  cache_file = in.text("cache_file", cache_file, "keeps the built map on disk and memory-maps it when it was made from the same rasters (path, size, time) and options; empty = no cache");
}

nlohmann::json MapOptions::to_json() const {
  nlohmann::json j;
  j["file"] = file;
  j["rasters"] = rasters;
  j["area"] = area ? map_area_text(*area) : "";
  j["px_per_m"] = px_per_m;
  j["nodata"] = nodata ? nlohmann::json(*nodata) : nlohmann::json(nullptr);
  j["resampling"] = resampling;
  j["max_megapixels"] = max_megapixels;
  j["cache_file"] = cache_file;
  j["georeference_sigma_m"] = georeference_sigma_m;
  j["dem"] = dem;
  j["dem_altitude_zero_m"] = dem_altitude_zero_m;
  return j;
}

}  // namespace hopnav
