#include "hopnav/config/flight_log_options.hpp"

#include <filesystem>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/config/paths.hpp"

namespace hopnav {

void FlightLogOptions::read(JsonReader& in, const std::string& base_dir) {
  enabled = in.boolean("enabled", enabled);
  directory = resolve_path(in.text("directory", directory), base_dir);
  fsync = in.choice("fsync", fsync, {"every_fix", "interval", "never"});
  fsync_interval_s = in.number("fsync_interval_s", fsync_interval_s, 0.0, 3600.0);
  max_listed_flights = in.integer("max_listed_flights", max_listed_flights, 0, 10000);
}

nlohmann::json FlightLogOptions::to_json() const {
  return {{"enabled", enabled},
          {"directory", directory},
          {"fsync", fsync},
          {"fsync_interval_s", fsync_interval_s},
          {"max_listed_flights", max_listed_flights}};
}

}  // namespace hopnav
