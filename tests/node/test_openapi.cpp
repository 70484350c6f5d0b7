// The OpenAPI 3 document of the HTTP API (docs/openapi.json, served at
// /api/v1/openapi.json) against the server: every route the server has is in
// it, and every documented response is what a running node sends — status,
// content type and, for JSON, the body against the documented schema.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <thread>
#include <fstream>
#include <set>
#include <sstream>

#include "http/api_routes.hpp"
#include "node_test_support.hpp"
#include "support/child_process.hpp"
#include "support/dds_domain.hpp"
#include "support/demo_dataset.hpp"
#include "support/time_scale.hpp"
// Last: it pulls in <resolv.h>, whose _res macro breaks Eigen headers after it.
#include <httplib.h>

namespace {

using namespace std::chrono_literals;
using hopnav::test::ChildProcess;
using hopnav::test::program;
using hopnav::test::scaled;
using hopnav::test::scaled_rate;
using nlohmann::json;

const int kDomain = hopnav::test::test_domain();
constexpr int kFrames = 12;

json document() { return json::parse(hopnav::api::openapi_document()); }

// The part of JSON Schema the document uses: $ref, allOf, type, nullable,
// enum, required, properties, additionalProperties, items. Returns what does
// not match (empty when everything does), with the JSON pointer of each.
void validate(const json& doc, const json& schema, const json& value, const std::string& at,
              std::vector<std::string>& problems) {
  if (schema.contains("$ref")) {
    const std::string ref = schema.at("$ref");
    return validate(doc, doc.at(json::json_pointer(ref.substr(1))), value, at, problems);
  }
  if (value.is_null() && schema.value("nullable", false)) return;
  if (schema.contains("allOf")) {
    for (const auto& part : schema.at("allOf")) validate(doc, part, value, at, problems);
  }
  if (schema.contains("enum") && std::find(schema["enum"].begin(), schema["enum"].end(), value) == schema["enum"].end()) {
    problems.push_back(at + ": " + value.dump() + " is not one of " + schema["enum"].dump());
  }
  if (!schema.contains("type")) return;
  const std::string type = schema.at("type");
  const bool ok = (type == "object" && value.is_object()) || (type == "array" && value.is_array()) ||
                  (type == "string" && value.is_string()) || (type == "boolean" && value.is_boolean()) ||
                  (type == "integer" && value.is_number_integer()) || (type == "number" && value.is_number());
  if (!ok) {
    problems.push_back(at + ": " + value.dump().substr(0, 80) + " is not " + type);
    return;
  }
  if (type == "object") {
    for (const auto& key : schema.value("required", json::array())) {
      if (!value.contains(key.get<std::string>())) problems.push_back(at + ": no '" + key.get<std::string>() + "'");
    }
    const json properties = schema.value("properties", json::object());
    for (const auto& [key, item] : value.items()) {
      if (properties.contains(key)) {
        validate(doc, properties.at(key), item, at + "/" + key, problems);
      } else if (schema.contains("additionalProperties") && schema["additionalProperties"].is_object()) {
        validate(doc, schema["additionalProperties"], item, at + "/" + key, problems);
      }
    }
  }
  if (type == "array" && schema.contains("items")) {
    for (size_t i = 0; i < value.size(); ++i) validate(doc, schema["items"], value[i], at + "/" + std::to_string(i), problems);
  }
}

std::string plain_type(const std::string& content_type) { return content_type.substr(0, content_type.find(';')); }

TEST(OpenApi, DescribesEveryRouteTheServerHas) {
  const json doc = document();
  EXPECT_EQ(doc.at("openapi"), "3.0.3");
  std::set<std::string> documented, served;
  for (const auto& [path, item] : doc.at("paths").items()) {
    documented.insert(path);
    EXPECT_TRUE(item.contains("get")) << path;
    EXPECT_FALSE(item["get"].value("summary", "").empty()) << path;
    EXPECT_TRUE(item["get"]["responses"].contains("200")) << path;
  }
  for (const auto& r : hopnav::api::routes()) served.insert(r.path);
  for (const auto& p : hopnav::api::dashboard_paths()) served.insert(p);
  EXPECT_EQ(documented, served);
  // The document in the binary is the one in docs/.
  EXPECT_EQ(json::parse(hopnav::test::text_of(hopnav::test::repo_path("docs/openapi.json"))), doc);
}

TEST(OpenApi, EveryDocumentedResponseIsWhatTheServerSends) {
  const json doc = document();
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  const std::string log = testing::TempDir() + "openapi_node.log";
  std::filesystem::remove_all(hopnav::test::flight_log_dir());
  ChildProcess node(hopnav::test::node_command({"--domain", std::to_string(kDomain), "--http-port", "0", "--quiet"}), log);
  const int port = hopnav::test::port_from_log(log, scaled(30s));
  ASSERT_GT(port, 0) << "the node never said where it listens";
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(10, 0);

  std::set<std::string> exercised;  // "path status"
  auto check = [&](const std::string& documented_path, const std::string& request, int status,
                   const std::string& method = "GET") {
    SCOPED_TRACE(method + " " + request);
    const auto r = method == "GET" ? c.Get(request.c_str()) : c.Post(request.c_str(), "", "text/plain");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, status) << r->body.substr(0, 300);
    const json& responses = doc["paths"][documented_path]["get"]["responses"];
    const std::string code = std::to_string(status);
    ASSERT_TRUE(responses.contains(code)) << documented_path << " does not document " << code;
    json response = responses[code];
    if (response.contains("$ref")) response = doc.at(json::json_pointer(response["$ref"].get<std::string>().substr(1)));
    exercised.insert(documented_path + " " + code);
    if (!response.contains("content")) {
      return;
    }
    const std::string type = plain_type(r->get_header_value("Content-Type"));
    const json& content = response["content"];
    const std::string documented_type = content.begin().key();
    if (documented_type != "*/*") {
      EXPECT_EQ(type, documented_type);
    }
    if (type == "application/json" || type == "application/geo+json") {
      std::vector<std::string> problems;
      validate(doc, content.begin().value().at("schema"), json::parse(r->body), "", problems);
      EXPECT_TRUE(problems.empty()) << ::testing::PrintToString(problems);
    }
  };

  // Before any frame.
  check("/livez", "/livez", 200);
  check("/readyz", "/readyz", 503);
  check("/healthz", "/healthz", 503);
  check("/api/v1/status", "/api/v1/status", 200);
  check("/api/v1/trajectory", "/api/v1/trajectory", 200);

  const hopnav::NodeConfig config = hopnav::test::node_config(kDomain);
  hopnav::dds::Participant participant(config.node.participant("hopnav_test"));
  hopnav::test::OutputRecorder heard(participant, config.node);
  ASSERT_TRUE(heard.wait_matched(scaled(30s)));
  ChildProcess replay({program("hopnav-replay"), d.folder, "--rate", scaled_rate(20), "--domain", std::to_string(kDomain),
                       "--linger", "0.2", "--frames", std::to_string(kFrames), "--gps"},
                      testing::TempDir() + "openapi_replay.log");
  ASSERT_EQ(replay.wait(scaled(120s)), 0);
  ASSERT_TRUE(heard.wait_statuses(kFrames, scaled(30s)));

  // While tracking.
  check("/readyz", "/readyz", 200);
  check("/healthz", "/healthz", 200);
  check("/api/v1/status", "/api/v1/status", 200);
  check("/api/v1/map", "/api/v1/map", 200);
  check("/api/v1/trajectory", "/api/v1/trajectory?since=-1&limit=5", 200);
  check("/api/v1/trajectory", "/api/v1/trajectory?limit=abc", 400);
  check("/api/v1/vehicles", "/api/v1/vehicles", 200);
  check("/api/v1/flights", "/api/v1/flights", 200);
  const json flights = json::parse(c.Get("/api/v1/flights")->body);
  ASSERT_FALSE(flights.at("flights").empty());
  check("/api/v1/flights/{id}", "/api/v1/flights/" + flights["flights"][0]["id"].get<std::string>(), 200);
  check("/api/v1/flights/{id}", "/api/v1/flights/no%20such", 400);
  check("/api/v1/flights/{id}", "/api/v1/flights/flight-19700101T000000Z-0", 404);
  check("/api/v1/openapi.json", "/api/v1/openapi.json", 200);
  check("/metrics", "/metrics", 200);
  const json map = json::parse(c.Get("/api/v1/map")->body);
  const int z = map.at("tiles").at("native_zoom");
  const double lat = (map["bounds"]["north"].get<double>() + map["bounds"]["south"].get<double>()) / 2;
  const double lon = (map["bounds"]["east"].get<double>() + map["bounds"]["west"].get<double>()) / 2;
  const double n = std::pow(2.0, z);
  const int x = static_cast<int>((lon + 180.0) / 360.0 * n);
  const int y = static_cast<int>((1.0 - std::asinh(std::tan(lat * M_PI / 180.0)) / M_PI) / 2.0 * n);
  check("/tiles/{z}/{x}/{y}.png", "/tiles/" + std::to_string(z) + "/" + std::to_string(x) + "/" + std::to_string(y) + ".png", 200);
  check("/tiles/{z}/{x}/{y}.png", "/tiles/a/b/c.png", 400);
  check("/tiles/{z}/{x}/{y}.png", "/tiles/30/0/0.png", 404);
  check("/", "/", 200);
  check("/js/{file}", "/js/map_view.js", 200);
  check("/js/{file}", "/js/no_such_module.js", 404);
  check("/vendor/leaflet/{file}", "/vendor/leaflet/leaflet.js", 200);
  check("/vendor/leaflet/{file}", "/vendor/leaflet/no_such_file.js", 404);
  for (const auto& r : hopnav::api::routes()) {
    std::string request = r.path;
    if (request == "/api/v1/flights/{id}") request = "/api/v1/flights/x";
    if (request == "/tiles/{z}/{x}/{y}.png") request = "/tiles/1/0/0.png";
    check(r.path, request, 405, "POST");
  }
  check("/", "/", 405, "POST");
  check("/js/{file}", "/js/map_view.js", 405, "POST");
  check("/vendor/leaflet/{file}", "/vendor/leaflet/leaflet.js", 405, "POST");
  // The event stream: its status and type; with every stream the server
  // allows open (half its workers), the next is refused.
  {
    const int allowed = std::max(1, config.http.threads / 2);
    std::atomic<int> open{0};
    std::vector<std::unique_ptr<httplib::Client>> clients;
    std::vector<std::thread> streams;
    std::string type;
    for (int k = 0; k < allowed; ++k) {
      clients.push_back(std::make_unique<httplib::Client>("127.0.0.1", port));
      httplib::Client& sse = *clients.back();
      streams.emplace_back([&sse, &open, &type, k] {
        sse.Get(
            "/api/v1/events",
            [&](const httplib::Response& res) {
              if (res.status == 200) ++open;
              if (k == 0) type = plain_type(res.get_header_value("Content-Type"));
              return true;
            },
            [](const char*, size_t) { return true; });
      });
    }
    const auto deadline = std::chrono::steady_clock::now() + scaled(10s);
    while (open < allowed && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(20ms);
    EXPECT_EQ(open.load(), allowed);
    EXPECT_EQ(type, "text/event-stream");
    exercised.insert("/api/v1/events 200");
    check("/api/v1/events", "/api/v1/events", 503);
    for (auto& client : clients) client->stop();
    for (auto& t : streams) t.join();
  }

  // What this test cannot bring about, and where it is tested instead.
  const std::set<std::string> elsewhere = {
      "/livez 503",  // the node's process loop stalled for 3 s: not brought about by any test
      "/ 303",       // the token login: NodeHttp.WithATokenOnlyTheProbesAnswerWithoutIt
  };
  for (const auto& [path, item] : doc["paths"].items()) {
    for (const auto& [code, response] : item["get"]["responses"].items()) {
      const std::string key = path + " " + code;
      if (code == "401") continue;  // without a token configured no route asks for one: NodeHttp's token test
      EXPECT_TRUE(exercised.count(key) || elsewhere.count(key)) << key << " is documented but not checked";
    }
  }
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);
}

}  // namespace
