#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace hopnav {
class JsonReader;

// The flight log on disk ("flight_log" in the configuration file).
struct FlightLogOptions {
  bool enabled = true;
  // One file per flight in this folder (created); relative to the config file.
  std::string directory = "../flights";
  // When the file is forced to the disk (each line is always flushed to the
  // operating system, so a crash of the node loses nothing; fsync also
  // survives a crash of the machine): "every_fix" (safest, a disk write per
  // fix), "interval" (at most every fsync_interval_s) or "never".
  std::string fsync = "interval";
  double fsync_interval_s = 1.0;
  // How many earlier flights the HTTP API lists (newest first).
  int max_listed_flights = 20;

  void read(JsonReader& in, const std::string& base_dir);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
