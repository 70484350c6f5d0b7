// A map cache file (map.cache_file): the header, the grid it claims and the
// rasters' extent against the file's length, and the terrain a map file
// made with --dem holds. A file that loads is read in full, so a grid
// larger than the file would fault here.
#include <opencv2/core.hpp>

#include "fuzz_support.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/geo/map_cache.hpp"

namespace {
// The key the seed files were written with (any options: the key is opaque).
const nlohmann::json& seed_key() {
  static const nlohmann::json key = {{"format", 1}, {"fuzz", true}};
  return key;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = hopnav::fuzz::scratch_folder("map_cache") + "/map.hopmap";
  hopnav::fuzz::write_file(path, std::string(reinterpret_cast<const char*>(data), size));
  try {
    if (auto map = hopnav::load_map_cache(path, seed_key())) {
      volatile double total = cv::sum(map->grey())[0] + cv::sum(map->valid())[0];
      (void)total;
      (void)map->pixel_to_latlon({0.0, 0.0});
    }
  } catch (const hopnav::Error&) {
  }
  try {
    if (auto terrain = hopnav::load_map_file_terrain(path)) {
      volatile double total = cv::sum(terrain->heights())[0] + terrain->mean();
      (void)total;
    }
  } catch (const hopnav::Error&) {
  }
  return 0;
}
