#include "hopnav/geo/map_options.hpp"

#include "hopnav/config/json_reader.hpp"

namespace hopnav {

void MapOptions::read(JsonReader& in) {
  rasters = in.texts("rasters", rasters, "the map imagery: GeoTIFF, JPEG2000, VRT, PNG/JPEG with world file and .prj; paths relative to the config file; several are mosaicked, finest first");
  px_per_m = in.number("px_per_m", px_per_m, 0.0, 1000.0, "grid resolution of the map; 0 = the finest input's (paper: 3.15 px/m)");
  nodata = in.optional_number("nodata", nodata, -1.0e12, 1.0e12, "input value meaning \"no data\" when a file declares none; null = none");
  resampling = in.choice("resampling", resampling, {"auto", "nearest", "bilinear", "cubic", "average"}, "onto the map grid: auto = area average where the input is finer, else bilinear");
  max_megapixels = in.number("max_megapixels", max_megapixels, 0.001, 2000.0, "largest map grid built; a bigger one (a wrong world file, a px_per_m far finer than the imagery) is an error before anything is allocated");
  georeference_sigma_m = in.number("georeference_sigma_m", georeference_sigma_m, 0.0, 1e5, "the imagery's own horizontal georeference error, 1-sigma, m; every fix's covariance includes it (0 = the map is exact)");
  cache_file = in.text("cache_file", cache_file, "keeps the built map on disk and memory-maps it when it was made from the same rasters (path, size, time) and options; empty = no cache");
}

nlohmann::json MapOptions::to_json() const {
  nlohmann::json j;
  j["rasters"] = rasters;
  j["px_per_m"] = px_per_m;
  j["nodata"] = nodata ? nlohmann::json(*nodata) : nlohmann::json(nullptr);
  j["resampling"] = resampling;
  j["max_megapixels"] = max_megapixels;
  j["cache_file"] = cache_file;
  j["georeference_sigma_m"] = georeference_sigma_m;
  return j;
}

}  // namespace hopnav
