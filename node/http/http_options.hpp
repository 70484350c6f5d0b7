#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace hopnav {
class JsonReader;

// The embedded HTTP server ("http" in the configuration file).
struct HttpOptions {
  bool enabled = true;
  std::string bind_address = "127.0.0.1";  // loopback: binding elsewhere is an explicit choice
  int port = 8080;
  // /readyz: frames must have arrived and a fix been made this recently.
  double max_frame_age_s = 5.0;
  double max_fix_age_s = 30.0;
  int threads = 4;                 // request workers
  double read_timeout_s = 5.0, write_timeout_s = 5.0;
  int max_body_bytes = 4096;       // GET-only API: bodies are not expected
  int max_trajectory_points = 10000;  // per request
  // The dashboard: web/ of the repository (static/ is served at /, Leaflet
  // from node_modules/ at /vendor/leaflet/). Relative to the config file.
  std::string web_root = "../web";

  void read(JsonReader& in, const std::string& base_dir);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
