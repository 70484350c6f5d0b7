#pragma once
// The JSON documents of the HTTP API, built from the flight record (pure
// functions: the server only routes and serialises).
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "hopnav/geo/map.hpp"
#include "hopnav/telemetry/flight_log.hpp"
#include "hopnav/telemetry/flight_record.hpp"
#include "http/http_options.hpp"
#include "navigation_node.hpp"

namespace hopnav::api {

// /readyz: every check with its value; ready when all pass.
nlohmann::json readiness(const FlightRecord::Snapshot& s, const HttpOptions& options, bool* ready);

nlohmann::json status(const FlightRecord::Snapshot& s, const NodeConfig& config, const Map& map);

nlohmann::json map_info(const NodeConfig& config, const Map& map);

// RFC 7946 FeatureCollection ([lon, lat]): one Point per frame with a
// position (properties: time, state, MD, PSR, sigma, level) and the track as
// a LineString; the same for GPS fixes when there are any.
nlohmann::json trajectory(const std::vector<TrackPoint>& track, const std::vector<GpsPoint>& gps);

nlohmann::json vehicles(const std::map<std::string, VehiclePose>& v, const std::string& own_namespace);

// The flight logs on disk, newest first; `current_id` is this run's.
nlohmann::json flights(const std::vector<FlightArchive::Summary>& list, const std::string& current_id);
// One flight log as GeoJSON (as the trajectory, without GPS) with its summary.
nlohmann::json flight(const FlightLogContents& c, bool current);

// One frame as an event's data (the same fields as a trajectory point).
nlohmann::json frame_event(const TrackPoint& p);
// The event of one GPS fix received (comparison only).
nlohmann::json gps_event(const GpsPoint& g);

// Prometheus text exposition format (version 0.0.4).
std::string metrics(const FlightRecord::Snapshot& s);

// A query parameter as a bounded integer: empty when absent, an error message
// when malformed or out of range.
struct IntegerParam {
  std::optional<std::int64_t> value;
  std::string error;
};
IntegerParam parse_integer(const std::string& name, const std::string& text, std::int64_t min, std::int64_t max);

// "{z}/{x}/{y}.png" (what follows /tiles/): the tile, or the error message.
struct TilePath {
  int z = 0, x = 0, y = 0;
  std::string error;  // empty when valid
};
TilePath parse_tile_path(const std::string& path);

// The query of /api/v1/trajectory: since (t_ns, -1 = from the start) and
// limit (1..max_points, default max_points); any other key is an error.
struct TrajectoryQuery {
  std::int64_t since = -1, limit = 0;
  std::string error;  // empty when valid
};
TrajectoryQuery parse_trajectory_query(const std::multimap<std::string, std::string>& params, std::int64_t max_points);

}  // namespace hopnav::api
