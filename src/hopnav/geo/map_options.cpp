#include "hopnav/geo/map_options.hpp"

#include "hopnav/config/json_reader.hpp"

namespace hopnav {

void MapOptions::read(JsonReader& in) {
  rasters = in.texts("rasters", rasters);
  px_per_m = in.number("px_per_m", px_per_m, 0.0, 1000.0);
  nodata = in.optional_number("nodata", nodata, -1.0e12, 1.0e12);
  resampling = in.choice("resampling", resampling, {"auto", "nearest", "bilinear", "cubic", "average"});
  max_megapixels = in.number("max_megapixels", max_megapixels, 0.001, 2000.0);
  cache_file = in.text("cache_file", cache_file);
}

nlohmann::json MapOptions::to_json() const {
  nlohmann::json j;
  j["rasters"] = rasters;
  j["px_per_m"] = px_per_m;
  j["nodata"] = nodata ? nlohmann::json(*nodata) : nlohmann::json(nullptr);
  j["resampling"] = resampling;
  j["max_megapixels"] = max_megapixels;
  j["cache_file"] = cache_file;
  return j;
}

}  // namespace hopnav
