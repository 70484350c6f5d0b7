#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "hopnav/sim/scenario.hpp"

namespace hopnav {

struct SimulationSummary {
  int frames = 0;
  double duration_s = 0.0;
  double path_length_m = 0.0;
  double footprint_width_m = 0.0;   // nadir footprint at the mean altitude
  double footprint_height_m = 0.0;
  double mean_altitude_m = 0.0;
  nlohmann::json placement;
  nlohmann::json to_json() const;
};

using Progress = std::function<void(int done, int total)>;

// Renders the scenario into a dataset folder (dataset.hpp). Deterministic:
// the same scenario and seed give byte-identical tables and frames.
SimulationSummary simulate(const Scenario& scenario, const std::string& out_dir, const Progress& progress);

}  // namespace hopnav
