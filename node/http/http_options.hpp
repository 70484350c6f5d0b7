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
  int threads = 8;                 // request workers (a keep-alive connection holds one)
  int keep_alive_requests = 100;   // per connection, then it is closed
  double read_timeout_s = 5.0, write_timeout_s = 5.0;
  int max_body_bytes = 4096;       // GET-only API: bodies are not expected
  int max_trajectory_points = 10000;  // per request
  // The dashboard: web/ of the repository (static/ is served at /, Leaflet
  // from node_modules/ at /vendor/leaflet/). Relative to the config file.
  std::string web_root = "../web";
  // A bearer token every route but /livez and /readyz then needs (empty:
  // none). The environment variable HOPNAV_HTTP_TOKEN, when set, takes its
  // place, so that the secret need not be in a file. Echoed as "(set)".
  std::string token;

  void read(JsonReader& in, const std::string& base_dir);
  nlohmann::json to_json() const;
  // Throws Error unless `token` is empty or 16 to 256 characters of RFC 6750's
  // b64token alphabet (letters, digits, - . _ ~ + / =).
  static void check_token(const std::string& where, const std::string& token);
  // HOPNAV_HTTP_TOKEN over the configured token.
  void take_token_from_environment();
};

}  // namespace hopnav
