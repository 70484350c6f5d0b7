#include "http/http_options.hpp"

#include <cstdlib>
#include <filesystem>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/config/paths.hpp"
#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {
constexpr int kMaxPort = 65535;
constexpr double kMaxSeconds = 86400.0;
constexpr size_t kMinTokenLength = 16, kMaxTokenLength = 256;
constexpr const char* kTokenVariable = "HOPNAV_HTTP_TOKEN";
}  // namespace

void HttpOptions::check_token(const std::string& where, const std::string& token) {
  if (token.empty()) return;
  if (token.size() < kMinTokenLength || token.size() > kMaxTokenLength) {
    throw Error(where + " must be " + std::to_string(kMinTokenLength) + " to " + std::to_string(kMaxTokenLength) +
                " characters");
  }
  for (char c : token) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                    c == '.' || c == '_' || c == '~' || c == '+' || c == '/' || c == '=';
    if (!ok) throw Error(where + " may hold only letters, digits and - . _ ~ + / =");
  }
}

void HttpOptions::take_token_from_environment() {
  const char* value = std::getenv(kTokenVariable);
  if (value == nullptr || *value == '\0') return;
  check_token(kTokenVariable, value);
  token = value;
}

void HttpOptions::read(JsonReader& in, const std::string& base_dir) {
  enabled = in.boolean("enabled", enabled, "serve the HTTP API and dashboard");
  bind_address = in.text("bind_address", bind_address, "address to listen on (loopback by default)");
  port = in.integer("port", port, 0, kMaxPort, "port; 0 = any free port (logged)");
  max_frame_age_s = in.number("max_frame_age_s", max_frame_age_s, 0.0, kMaxSeconds, "/readyz fails when no frame arrived for this long");
  max_fix_age_s = in.number("max_fix_age_s", max_fix_age_s, 0.0, kMaxSeconds, "/readyz fails when no fix for this long");
  threads = in.integer("threads", threads, 1, 64, "HTTP worker threads (at nice 10)");
  keep_alive_requests = in.integer("keep_alive_requests", keep_alive_requests, 1, 100000, "requests per kept-alive connection");
  read_timeout_s = in.number("read_timeout_s", read_timeout_s, 0.1, 600.0, "request read timeout");
  write_timeout_s = in.number("write_timeout_s", write_timeout_s, 0.1, 600.0, "response write timeout");
  max_body_bytes = in.integer("max_body_bytes", max_body_bytes, 0, 1 << 20, "largest request body accepted");
  max_trajectory_points = in.integer("max_trajectory_points", max_trajectory_points, 1, 1000000, "most points /api/v1/trajectory returns at once (and keeps)");
  token = in.text("token", token, "bearer token required on every route but /livez; empty = none; HOPNAV_HTTP_TOKEN overrides");
  check_token("config: 'http.token'", token);
  web_root = resolve_path(in.text("web_root", web_root, "the dashboard's folder, relative to the config file; empty = no dashboard"), base_dir);
}

nlohmann::json HttpOptions::to_json() const {
  return {{"enabled", enabled},
          {"bind_address", bind_address},
          {"port", port},
          {"max_frame_age_s", max_frame_age_s},
          {"max_fix_age_s", max_fix_age_s},
          {"threads", threads},
          {"keep_alive_requests", keep_alive_requests},
          {"read_timeout_s", read_timeout_s},
          {"write_timeout_s", write_timeout_s},
          {"max_body_bytes", max_body_bytes},
          {"max_trajectory_points", max_trajectory_points},
          {"web_root", web_root},
          {"token", token.empty() ? "" : "(set)"}};
}

}  // namespace hopnav
