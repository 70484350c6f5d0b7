#pragma once
// The HTTP API's route table and its OpenAPI 3 document (docs/openapi.json,
// compiled into the node). StatusServer serves exactly the routes of the
// table; the test checks that the document describes every one of them and
// that the server sends what the document says.
#include <string>
#include <vector>

namespace hopnav::api {

struct Route {
  const char* path;     // as the OpenAPI document names it: "/api/v1/flights/{id}"
  const char* pattern;  // as cpp-httplib matches it: R"(/api/v1/flights/([^/]+))"
};

// Every route with a handler (GET and HEAD; other methods answer 405).
const std::vector<Route>& routes();

// What the dashboard's mount points serve, as the document names it.
const std::vector<std::string>& dashboard_paths();

// docs/openapi.json as built into this program.
const std::string& openapi_document();

}  // namespace hopnav::api
