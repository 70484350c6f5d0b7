#include "http/api_routes.hpp"

namespace hopnav::api {

// Generated at build time from docs/openapi.json (node/CMakeLists.txt).
extern const char* const kOpenApiJson;

const std::vector<Route>& routes() {
  static const std::vector<Route> table = {
      {"/livez", "/livez"},
      {"/readyz", "/readyz"},
      {"/healthz", "/healthz"},
      {"/api/v1/status", "/api/v1/status"},
      {"/api/v1/map", "/api/v1/map"},
      {"/api/v1/trajectory", "/api/v1/trajectory"},
      {"/api/v1/events", "/api/v1/events"},
      {"/api/v1/vehicles", "/api/v1/vehicles"},
      {"/api/v1/flights", "/api/v1/flights"},
      {"/api/v1/flights/{id}", R"(/api/v1/flights/([^/]+))"},
      {"/api/v1/openapi.json", "/api/v1/openapi.json"},
      {"/metrics", "/metrics"},
      {"/tiles/{z}/{x}/{y}.png", R"(/tiles/(.*))"},
  };
  return table;
}

const std::vector<std::string>& dashboard_paths() {
  static const std::vector<std::string> paths = {"/", "/js/{file}", "/vendor/leaflet/{file}"};
  return paths;
}

const std::string& openapi_document() {
  static const std::string document = kOpenApiJson;
  return document;
}

}  // namespace hopnav::api
