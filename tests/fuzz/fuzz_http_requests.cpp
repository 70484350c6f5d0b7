// What the HTTP server parses from a request before any handler runs, the
// input's parts cut at NUL bytes: tile paths, the trajectory query
// (key=value&...), the token check (path, Authorization, Cookie) and
// flight ids.
#include <map>

#include "fuzz_support.hpp"
#include "hopnav/telemetry/flight_log.hpp"
#include "http/access.hpp"
#include "http/api_documents.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto parts = hopnav::fuzz::split_parts(data, size, 5);
  (void)hopnav::api::parse_tile_path(parts[0]);
  std::multimap<std::string, std::string> params;
  size_t at = 0;
  const std::string& query = parts[1];
  while (at <= query.size()) {
    const size_t end = std::min(query.find('&', at), query.size());
    const std::string pair = query.substr(at, end - at);
    const size_t eq = pair.find('=');
    params.emplace(pair.substr(0, eq), eq == std::string::npos ? "" : pair.substr(eq + 1));
    at = end + 1;
  }
  (void)hopnav::api::parse_trajectory_query(params, 10000);
  (void)hopnav::api::check_access({parts[2], parts[3], parts[4]}, "s3cret-token-0123456789");
  (void)hopnav::api::cookie_value(parts[4], hopnav::api::kTokenCookie);
  (void)hopnav::valid_flight_id(parts[0]);
  return 0;
}
