#include "http/api_documents.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace hopnav::api {
namespace {

// JSON has no NaN: unknown numbers are null.
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json point_json(const TrackPoint& p) {
  return {{"t_ns", p.t_ns},
          {"time_s", static_cast<double>(p.t_ns) * 1e-9},
          {"state", p.state},
          {"reason", p.reason},
          {"lat", p.has_position ? nlohmann::json(p.position.lat) : nlohmann::json(nullptr)},
          {"lon", p.has_position ? nlohmann::json(p.position.lon) : nlohmann::json(nullptr)},
          {"sigma_m", p.sigma_m},
          {"md", number_or_null(p.md)},
          {"psr", number_or_null(p.psr)},
          {"level", p.level},
          {"global_search_running", p.global_search_running},
          {"gps_distance_m", number_or_null(p.gps_distance_m)}};
}

nlohmann::json optional_seconds(const std::optional<double>& s) { return s ? nlohmann::json(*s) : nlohmann::json(nullptr); }

// Prometheus label values: backslash, quote and newline escaped.
std::string label(const std::string& v) {
  std::string out;
  for (char c : v) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

}  // namespace

nlohmann::json frame_event(const TrackPoint& p) { return point_json(p); }

nlohmann::json gps_event(const GpsPoint& g) {
  return {{"t_ns", g.t_ns}, {"time_s", static_cast<double>(g.t_ns) * 1e-9}, {"lat", g.position.lat}, {"lon", g.position.lon}};
}

nlohmann::json readiness(const FlightRecord::Snapshot& s, const HttpOptions& o, bool* ready) {
  const bool frames = s.seconds_since_frame && *s.seconds_since_frame <= o.max_frame_age_s;
  const bool fix = s.seconds_since_fix && *s.seconds_since_fix <= o.max_fix_age_s;
  nlohmann::json checks = {
      {"map_loaded", {{"ok", true}}},
      {"frames_recent",
       {{"ok", frames}, {"seconds_since_frame", optional_seconds(s.seconds_since_frame)}, {"limit_s", o.max_frame_age_s}}},
      {"fix_recent",
       {{"ok", fix}, {"seconds_since_fix", optional_seconds(s.seconds_since_fix)}, {"limit_s", o.max_fix_age_s}}}};
  nlohmann::json failing = nlohmann::json::array();
  for (const auto& [name, check] : checks.items()) {
    if (!check.at("ok").get<bool>()) failing.push_back(name);
  }
  *ready = failing.empty();
  return {{"ready", *ready}, {"checks", checks}, {"failing", failing}};
}

nlohmann::json map_info(const NodeConfig& config, const Map& map) {
  const LatLon nw = map.pixel_to_latlon({0.0, 0.0});
  const LatLon se = map.pixel_to_latlon({static_cast<double>(map.width()), static_cast<double>(map.height())});
  const LatLon ne = map.pixel_to_latlon({static_cast<double>(map.width()), 0.0});
  const LatLon sw = map.pixel_to_latlon({0.0, static_cast<double>(map.height())});
  return {{"width_px", map.width()},
          {"height_px", map.height()},
          {"px_per_m", map.px_per_m()},
          {"bounds", {{"south", std::min(se.lat, sw.lat)},
                      {"west", std::min(nw.lon, sw.lon)},
                      {"north", std::max(nw.lat, ne.lat)},
                      {"east", std::max(ne.lon, se.lon)}}},
          {"corners", {{"nw", {nw.lat, nw.lon}}, {"ne", {ne.lat, ne.lon}}, {"se", {se.lat, se.lon}}, {"sw", {sw.lat, sw.lon}}}},
          {"sources", config.hop.map.rasters}};
}

nlohmann::json status(const FlightRecord::Snapshot& s, const NodeConfig& config, const Map& map) {
  nlohmann::json j;
  j["state"] = s.last ? s.last->state : "initialising";
  // No frame for longer than the localiser bridges: whatever the last frame
  // said, the node does not know where the vehicle is now (its next frame
  // re-initialises by global search).
  const double gap_s = config.hop.localizer.max_frame_gap_s;
  if (s.last && s.seconds_since_frame && *s.seconds_since_frame > gap_s) {
    j["state"] = "lost";
    j["state_reason"] = "no frame for more than " + std::to_string(static_cast<int>(gap_s)) + " s";
  } else {
    j["state_reason"] = nullptr;
  }
  j["last_frame"] = s.last ? point_json(*s.last) : nlohmann::json(nullptr);
  j["last_fix"] = s.last_fix ? point_json(*s.last_fix) : nlohmann::json(nullptr);
  j["seconds_since_frame"] = optional_seconds(s.seconds_since_frame);
  j["seconds_since_fix"] = optional_seconds(s.seconds_since_fix);
  j["uptime_s"] = s.uptime_s;
  j["rates"] = {{"frames_localised_per_s", s.frames_per_s}};
  j["counts"] = {{"frames_received", s.counters.images_received},
                 {"frames_localised", s.counters.images_localised},
                 {"frames_dropped_queue", s.counters.images_dropped_queue},
                 {"sensor_samples_dropped_queue", s.counters.sensors_dropped_queue},
                 {"attitude_received", s.counters.attitude_received},
                 {"altitude_received", s.counters.altitude_received},
                 {"fixes", s.fixes},
                 {"outputs", s.outputs},
                 {"gps_fixes", s.gps_fixes}};
  j["rejected"] = s.rejected;
  j["input_dropped"] = s.input_dropped;
  j["latency_ms"] = {{"p50", s.latency_p50_ms}, {"p90", s.latency_p90_ms}, {"p99", s.latency_p99_ms}};
  j["map"] = map_info(config, map);
  j["version"] = HOPNAV_VERSION;
  j["configuration"] = {{"preset", config.hop.preset},
                        {"namespace", config.node.vehicle_namespace},
                        {"domain_id", config.node.domain_id},
                        {"matcher", config.hop.localizer.matcher},
                        {"motion", config.hop.localizer.motion},
                        {"window_px", config.hop.hog.window},
                        {"md_threshold", config.hop.search.distance_threshold},
                        {"camera", config.hop.camera.to_json()}};
  return j;
}

nlohmann::json trajectory(const std::vector<TrackPoint>& track, const std::vector<GpsPoint>& gps) {
  nlohmann::json features = nlohmann::json::array();
  nlohmann::json line = nlohmann::json::array();
  std::int64_t last_t = 0;
  for (const TrackPoint& p : track) {
    last_t = std::max(last_t, p.t_ns);
    if (!p.has_position) continue;
    const nlohmann::json coordinates = {p.position.lon, p.position.lat};
    line.push_back(coordinates);
    nlohmann::json properties = point_json(p);
    properties.erase("lat");
    properties.erase("lon");
    properties["kind"] = "estimate";
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Point"}, {"coordinates", coordinates}}},
                        {"properties", properties}});
  }
  if (line.size() >= 2) {
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "LineString"}, {"coordinates", line}}},
                        {"properties", {{"kind", "estimate_track"}}}});
  }
  nlohmann::json gps_line = nlohmann::json::array();
  for (const GpsPoint& g : gps) {
    const nlohmann::json coordinates = {g.position.lon, g.position.lat};
    gps_line.push_back(coordinates);
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "Point"}, {"coordinates", coordinates}}},
                        {"properties", {{"kind", "gps"}, {"t_ns", g.t_ns}, {"time_s", static_cast<double>(g.t_ns) * 1e-9}}}});
  }
  if (gps_line.size() >= 2) {
    features.push_back({{"type", "Feature"},
                        {"geometry", {{"type", "LineString"}, {"coordinates", gps_line}}},
                        {"properties", {{"kind", "gps_track"}}}});
  }
  // A foreign member (RFC 7946, 6.1): where the next page starts.
  return {{"type", "FeatureCollection"}, {"features", features}, {"next_since", last_t}};
}

nlohmann::json flights(const std::vector<FlightArchive::Summary>& list, const std::string& current_id) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& f : list) {
    const nlohmann::json about = f.about.is_object() ? f.about : nlohmann::json::object();
    out.push_back({{"id", f.id},
                   {"current", f.id == current_id},
                   {"started_utc", about.value("started_utc", "")},
                   {"namespace", about.value("namespace", "")},
                   {"fixes", f.fixes},
                   {"bad_lines", f.bad_lines},
                   {"first_t_ns", f.first_t_ns},
                   {"last_t_ns", f.last_t_ns},
                   {"bytes", f.bytes},
                   {"url", "/api/v1/flights/" + f.id}});
  }
  return {{"flights", out}};
}

nlohmann::json flight(const FlightLogContents& c, bool current) {
  nlohmann::json j = trajectory(c.points, {});
  j.erase("next_since");
  j["flight"] = {{"id", c.id},
                 {"current", current},
                 {"about", c.about},
                 {"fixes", c.fixes},
                 {"points", c.points.size()},
                 {"bad_lines", c.bad_lines}};
  return j;
}

nlohmann::json vehicles(const std::map<std::string, VehiclePose>& v, const std::string& own) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& [ns, p] : v) {
    list.push_back({{"namespace", ns},
                    {"own", ns == own},
                    {"t_ns", p.t_ns},
                    {"lat", p.lat},
                    {"lon", p.lon},
                    {"sigma_m", p.sigma_m},
                    {"poses", p.poses}});
  }
  return {{"vehicles", list}};
}

std::string metrics(const FlightRecord::Snapshot& s) {
  std::ostringstream m;
  auto counter = [&](const char* name, const char* help, std::uint64_t value) {
    m << "# HELP " << name << ' ' << help << "\n# TYPE " << name << " counter\n" << name << ' ' << value << '\n';
  };
  counter("hopnav_frames_received_total", "Well-formed frames received.", s.counters.images_received);
  counter("hopnav_frames_localised_total", "Frames the localiser processed.", s.counters.images_localised);
  counter("hopnav_frames_dropped_total", "Frames dropped by the bounded queue (oldest first).",
          s.counters.images_dropped_queue);
  counter("hopnav_sensor_samples_dropped_total", "Sensor samples dropped by the bounded queue.",
          s.counters.sensors_dropped_queue);
  counter("hopnav_fixes_total", "Frames registered on the map.", s.fixes);
  counter("hopnav_gps_fixes_total", "GPS fixes received (comparison only).", s.gps_fixes);
  m << "# HELP hopnav_rejected_total Input rejected, by stage and reason.\n# TYPE hopnav_rejected_total counter\n";
  for (const auto& [reason, n] : s.input_dropped) {
    m << "hopnav_rejected_total{stage=\"input\",reason=\"" << label(reason) << "\"} " << n << '\n';
  }
  for (const auto& [reason, n] : s.rejected) {
    m << "hopnav_rejected_total{stage=\"localiser\",reason=\"" << label(reason) << "\"} " << n << '\n';
  }
  m << "# HELP hopnav_latency_seconds From a frame's arrival to its output.\n"
       "# TYPE hopnav_latency_seconds histogram\n";
  const auto& bounds = FlightRecord::latency_buckets_s();
  for (size_t i = 0; i < bounds.size(); ++i) {
    m << "hopnav_latency_seconds_bucket{le=\"" << bounds[i] << "\"} " << s.latency_buckets[i] << '\n';
  }
  m << "hopnav_latency_seconds_bucket{le=\"+Inf\"} " << s.outputs << '\n';
  m << "hopnav_latency_seconds_sum " << s.latency_sum_s << '\n';
  m << "hopnav_latency_seconds_count " << s.outputs << '\n';
  m << "# HELP hopnav_up_seconds Time since the node started.\n# TYPE hopnav_up_seconds gauge\n"
    << "hopnav_up_seconds " << s.uptime_s << '\n';
  m << "# HELP hopnav_registered Whether the last frame was registered (1) or not (0).\n"
       "# TYPE hopnav_registered gauge\n"
    << "hopnav_registered " << (s.last && s.last->state == "registered" ? 1 : 0) << '\n';
  return m.str();
}

IntegerParam parse_integer(const std::string& name, const std::string& text, std::int64_t min, std::int64_t max) {
  if (text.empty()) return {std::nullopt, "'" + name + "' is empty"};
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (errno != 0 || end == text.c_str() || *end != '\0') return {std::nullopt, "'" + name + "' is not an integer"};
  if (v < min || v > max) {
    return {std::nullopt, "'" + name + "' must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]"};
  }
  return {v, ""};
}

TilePath parse_tile_path(const std::string& path) {
  TilePath t;
  const size_t a = path.find('/'), b = a == std::string::npos ? a : path.find('/', a + 1);
  constexpr const char* kSuffix = ".png";
  constexpr size_t kSuffixLength = 4;
  if (b == std::string::npos || path.find('/', b + 1) != std::string::npos || path.size() < b + 1 + kSuffixLength ||
      path.compare(path.size() - kSuffixLength, kSuffixLength, kSuffix) != 0) {
    t.error = "tile path must be /tiles/{z}/{x}/{y}.png";
    return t;
  }
  constexpr int kMaxZoom = 30;
  const auto z = parse_integer("z", path.substr(0, a), 0, kMaxZoom);
  const auto x = parse_integer("x", path.substr(a + 1, b - a - 1), 0, INT32_MAX);
  const auto y = parse_integer("y", path.substr(b + 1, path.size() - b - 1 - kSuffixLength), 0, INT32_MAX);
  for (const auto* p : {&z, &x, &y}) {
    if (!p->value) {
      t.error = p->error;
      return t;
    }
  }
  t.z = static_cast<int>(*z.value);
  t.x = static_cast<int>(*x.value);
  t.y = static_cast<int>(*y.value);
  return t;
}

TrajectoryQuery parse_trajectory_query(const std::multimap<std::string, std::string>& params, std::int64_t max_points) {
  TrajectoryQuery q;
  q.limit = max_points;
  for (const auto& [key, value] : params) {
    if (key != "since" && key != "limit") {
      q.error = "unknown query parameter '" + key + "'";
      return q;
    }
    if (params.count(key) > 1) {
      q.error = "'" + key + "' given more than once";
      return q;
    }
    const auto p = key == "since" ? parse_integer(key, value, -1, INT64_MAX) : parse_integer(key, value, 1, max_points);
    if (!p.value) {
      q.error = p.error;
      return q;
    }
    (key == "since" ? q.since : q.limit) = *p.value;
  }
  return q;
}

}  // namespace hopnav::api
