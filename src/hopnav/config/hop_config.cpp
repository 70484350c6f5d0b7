#include "hopnav/config/hop_config.hpp"
#include "hopnav/config/paths.hpp"

#include <filesystem>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"

namespace hopnav {

HopConfig HopConfig::from_preset(const std::string& name) {
  HopConfig c;
  c.preset = name;
  if (name == "paper") {
    // Every struct's defaults are the paper's values (method.md, "Parameters");
    // the paper has only tau_d as its outlier test.
    c.localizer.md_rise_limit = 0.0;
    c.localizer.confirm_reinit = false;
    c.localizer.reinit_jump_md_margin = -1.0;  // off
    c.localizer.reinit_jump_min_psr = 0.0;     // off
    c.localizer.first_fix_min_psr = 0.0;       // off
    c.localizer.reinit_radius_m = 0.0;  // the paper: global search over the whole map
    // The paper's one fixed window, centred below the camera.
    c.localizer.geometry.windows.clear();
    c.localizer.geometry.placement = "nadir";
    // The paper gives no uncertainty: one fixed sigma for every fix.
    c.localizer.uncertainty.fix_model = "fixed";
    // The paper's loop: the frame that needs a global search waits for it.
    c.localizer.search_worker.schedule = "inline";
    return c;
  }
  if (name == "hopnav") {
    // Measured best (README, "Accuracy"): 16-px cells halve the two-date error
    // of the paper's 32-px cells, and the sub-pixel refinement removes the
    // Delta_c = 4 px grid quantisation.
    c.hog.cell = 16;
    c.hog.block = 32;
    c.hog.stride = 16;
    c.search.refine = "subpixel";
    // Across dates the CFOG channels register where HOG's MD refuses or
    // misleads (docs/evaluation.md, clean flights: levir-2date 2.26 m at
    // 50 % failures against 4.49 m at 73 % with HOG on the same per-frame
    // windows; sentinel-2date 26.3 m at 0.7 % against 45.8 m at 12.6 %).
    c.localizer.matcher = "cfog";
    // A MEMS AHRS's heading is off by 1-3 degrees (docs/simulator.md): a
    // first fix across dates fails verification or lands off without the
    // turn searched (levir-2date, 12 s at 85 m: no fix in 60 frames).
    c.localizer.heading_search_deg = 4.0;
    c.localizer.heading_search_step_deg = 2.0;
    // A barometer measures height above the take-off ground: over relief
    // without a DEM the frame's scale is off by the relief's share of the
    // height (levir-low, 15 m under 40 m: 8.3 % wrong fixes without it).
    c.localizer.height_search_percent = 20.0;
    c.localizer.height_search_step_percent = 10.0;
    // Before a first fix the ground under the vehicle is unknown, DEM or
    // not: 30 % is 30 m of relief since take-off under 100 m.
    c.localizer.first_fix_height_percent = 30.0;
    // ... and a lost track's ground is where its flow lost the height
    // (levir-hills seed 4: 32.3 m, as flow alone, without; 9.5 m with).
    c.localizer.lost_track_height_percent = 30.0;
    // A height found off by 10-30 % says the flow's steps were scaled as far
    // off: a track the flow carries over such ground drifts by that share
    // (levir-hills seed 2: 34 m off at a 6 m sigma from the 3 % alone).
    c.localizer.flow_drift_from_heights = true;
    // ... and the flow's scale against the fixes measures that share on
    // every stretch a track keeps registering, between the searches.
    c.localizer.flow_scale_baseline_m = 50.0;
    // A lost track's drifted prediction makes its local fix a draw as much
    // as a find (levir-low: one wrong fix 47 m off held the track there).
    c.localizer.confirm_lost_fixes = true;
    return c;
  }
  throw Error("config: 'preset' = \"" + name + "\" is not one of: paper, hopnav");
}

const std::vector<std::string>& HopConfig::node_sections() {
  static const std::vector<std::string> sections = {"node", "http"};
  return sections;
}

namespace {
// One section: its options read, then any key nobody asked for refused.
template <typename Options, typename... Context>
void read_section(JsonReader& in, const char* name, Options& options, const Context&... context) {
  JsonReader section = in.child(name);
  options.read(section, context...);
  section.finish();
}
}  // namespace

HopConfig HopConfig::from_json(const nlohmann::json& j, const std::string& base_dir) {
  JsonReader in(j, "");
  HopConfig c = from_preset(in.choice("preset", "hopnav", {"paper", "hopnav"}));
  read_section(in, "map", c.map);
  for (auto& r : c.map.rasters) r = resolve_path(r, base_dir);
  if (!c.map.cache_file.empty()) c.map.cache_file = resolve_path(c.map.cache_file, base_dir);
  if (!c.map.file.empty()) c.map.file = resolve_path(c.map.file, base_dir);
  if (!c.map.dem.empty()) c.map.dem = resolve_path(c.map.dem, base_dir);
  read_section(in, "hog", c.hog);
  read_section(in, "hog_cache", c.hog_cache);
  read_section(in, "search", c.search);
  read_section(in, "global", c.global);
  read_section(in, "localizer", c.localizer);
  read_section(in, "camera", c.camera);
  read_section(in, "pipeline", c.pipeline);
  read_section(in, "flight_log", c.flight_log, base_dir);
  for (const auto& section : node_sections()) in.child(section);
  in.finish();
  return c;
}

HopConfig HopConfig::load(const std::string& file) {
  const std::string base = std::filesystem::path(file).parent_path().string();
  return from_json(read_json_file(file), base.empty() ? "." : base);
}

nlohmann::json HopConfig::to_json() const {
  return {{"preset", preset},
          {"map", map.to_json()},
          {"hog", hog.to_json()},
          {"hog_cache", hog_cache.to_json()},
          {"search", search.to_json()},
          {"global", global.to_json()},
          {"localizer", localizer.to_json()},
          {"camera", camera.to_json()},
          {"pipeline", pipeline.to_json()},
          {"flight_log", flight_log.to_json()}};
}

std::string source_dir() { return HOPNAV_SOURCE_DIR; }

}  // namespace hopnav
