#include "hopnav/config/flight_log_options.hpp"

#include <filesystem>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/config/paths.hpp"

namespace hopnav {

void FlightLogOptions::read(JsonReader& in, const std::string& base_dir) {
  enabled = in.boolean("enabled", enabled, "write every frame's estimate to a flight log (JSON lines)");
  directory = resolve_path(in.text("directory", directory, "where flight logs go, relative to the config file"), base_dir);
  fsync = in.choice("fsync", fsync, {"every_fix", "interval", "never"}, "when the log is flushed to disk: every_fix, interval or never");
  fsync_interval_s = in.number("fsync_interval_s", fsync_interval_s, 0.0, 3600.0, "fsync interval");
  max_listed_flights = in.integer("max_listed_flights", max_listed_flights, 0, 10000, "flights /api/v1/flights lists");
}

nlohmann::json FlightLogOptions::to_json() const {
  return {{"enabled", enabled},
          {"directory", directory},
          {"fsync", fsync},
          {"fsync_interval_s", fsync_interval_s},
          {"max_listed_flights", max_listed_flights}};
}

}  // namespace hopnav
