#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "hopnav/features/hog_cache_options.hpp"
#include "hopnav/features/hog_options.hpp"
#include "hopnav/geo/map_options.hpp"
#include "hopnav/localizer/localizer_options.hpp"
#include "hopnav/search/global_search_options.hpp"
#include "hopnav/search/particle_search_options.hpp"

namespace hopnav {

// Everything the registration core is configured with, one options struct per
// component. A file may start from a preset ("paper": the paper's values;
// "hopnav": our measured defaults) and override any key; unknown keys, wrong
// types and out-of-range values are errors naming the key.
struct HopConfig {
  std::string preset = "hopnav";
  MapOptions map;
  HogOptions hog;
  HogCacheOptions hog_cache;
  ParticleSearchOptions search;
  GlobalSearchOptions global;
  LocalizerOptions localizer;

  static HopConfig from_preset(const std::string& name);
  // Relative raster paths resolve against base_dir (the config file's folder).
  static HopConfig from_json(const nlohmann::json& j, const std::string& base_dir);
  static HopConfig load(const std::string& file);
  nlohmann::json to_json() const;
};

// The folder holding the repository (for the demo data and config/).
std::string source_dir();

}  // namespace hopnav
