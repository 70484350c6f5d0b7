#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopnav/config/flight_log_options.hpp"
#include "hopnav/features/hog_cache_options.hpp"
#include "hopnav/features/hog_options.hpp"
#include "hopnav/geo/map_options.hpp"
#include "hopnav/frame/camera_model.hpp"
#include "hopnav/localizer/localizer_options.hpp"
#include "hopnav/pipeline/pipeline_options.hpp"
#include "hopnav/search/global_search_options.hpp"
#include "hopnav/search/particle_search_options.hpp"

namespace hopnav {

// Everything the library is configured with, one options struct per
// component: the registration (map, hog, hog_cache, search, global), the
// localiser, the camera of the frames, the pipeline between input and
// localiser, and the flight log. The node's configuration is this plus its
// own "node" and "http" sections (node/node_config.hpp). A file may start
// from a preset ("paper": the paper's values; "hopnav": our measured
// defaults) and override any key; unknown keys, wrong types and
// out-of-range values are errors naming the key.
struct HopConfig {
  std::string preset = "hopnav";
  MapOptions map;
  HogOptions hog;
  HogCacheOptions hog_cache;
  ParticleSearchOptions search;
  GlobalSearchOptions global;
  LocalizerOptions localizer;
  CameraOptions camera;
  PipelineOptions pipeline;
  FlightLogOptions flight_log;

  static HopConfig from_preset(const std::string& name);
  // The node's own sections of a configuration file (node/node_config.hpp):
  // every program reads the same files, so they are accepted here and left
  // to the node to interpret and validate.
  static const std::vector<std::string>& node_sections();
  // Relative paths resolve against base_dir (the config file's folder).
  static HopConfig from_json(const nlohmann::json& j, const std::string& base_dir);
  static HopConfig load(const std::string& file);
  nlohmann::json to_json() const;
};

// The folder holding the repository (for the demo data and config/).
std::string source_dir();

}  // namespace hopnav
