// The node's HTTP API with curl-like requests while a replay runs: status
// codes, JSON and GeoJSON content, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <atomic>
#include <regex>
#include <thread>

#include "hopnav/geo/map_builder.hpp"
#include "hopnav/geo/tile_renderer.hpp"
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
constexpr int kFrames = 20;
// The first frame has no attitude before it; the second's global search
// (the first fix) is applied by the third.
constexpr int kFixes = kFrames - 2;

json get_json(httplib::Client& c, const std::string& path, int expected_status) {
  const auto r = c.Get(path.c_str());
  EXPECT_TRUE(r) << path;
  if (!r) return json();
  EXPECT_EQ(r->status, expected_status) << path << ": " << r->body;
  return json::parse(r->body);
}

// One flight through a node with HTTP, shared by the tests of this suite (they
// run in one process: see tests/node/CMakeLists.txt): the answers before the
// first frame, a live event stream open through the flight, then the API.
class NodeHttpFlight : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    flight_ = std::make_unique<Flight>();
    try {
      flight_->fly();
    } catch (const std::exception& e) {
      flight_->failure = e.what();
    }
  }
  static void TearDownTestSuite() { flight_.reset(); }
  void SetUp() override {
    ASSERT_TRUE(flight_->flown) << "the flight did not complete: " << flight_->failure;
  }

  struct Flight {
    std::unique_ptr<ChildProcess> node;
    int port = 0;
    json livez_before, readyz_before, healthz_before, status_before, trajectory_before;
    std::string stream;  // the event stream, as received
    int stream_fixes = 0;
    json status;         // after the flight
    bool flown = false;
    std::string failure;

    void fly() {
      const hopnav::Dataset& d = hopnav::test::demo_dataset();
      const std::string log = testing::TempDir() + "node_http.log";
      std::filesystem::remove_all(hopnav::test::flight_log_dir());
      node = std::make_unique<ChildProcess>(
          hopnav::test::node_command({"--domain", std::to_string(kDomain), "--http-port", "0", "--quiet"}), log);
      port = hopnav::test::port_from_log(log, scaled(30s));
      if (port <= 0) {
        failure = "the node never said where it listens";
        return;
      }
      httplib::Client c("127.0.0.1", port);
      c.set_read_timeout(10, 0);
      livez_before = get(c, "/livez");
      readyz_before = get(c, "/readyz");
      healthz_before = get(c, "/healthz");
      status_before = get(c, "/api/v1/status");
      trajectory_before = get(c, "/api/v1/trajectory");

      // A live event stream, open before the flight: every fix and state change.
      std::atomic<int> fixes{0};
      const auto stream_deadline = std::chrono::steady_clock::now() + scaled(120s);
      std::thread listener([&] {
        httplib::Client sse("127.0.0.1", port);
        sse.set_read_timeout(60, 0);
        sse.Get("/api/v1/events", [&](const char* data, size_t length) {
          stream.append(data, length);
          int count = 0;
          for (size_t at = stream.find("event: fix"); at != std::string::npos; at = stream.find("event: fix", at + 1)) ++count;
          fixes = count;
          // Hang up when all fixes are in, or at the deadline: the node's
          // heartbeats keep the stream alive, so a missing fix must not hang the test.
          return fixes < kFixes && std::chrono::steady_clock::now() < stream_deadline;
        });
      });
      ChildProcess replay({program("hopnav-replay"), d.folder, "--domain", std::to_string(kDomain), "--rate",
                           scaled_rate(20), "--frames", std::to_string(kFrames), "--gps", "--linger", "0.2"},
                          testing::TempDir() + "node_http_replay.log");
      const std::optional<int> replayed = replay.wait(scaled(60s));
      // The status counts what the node localised; poll until all frames are in.
      const auto until = std::chrono::steady_clock::now() + scaled(30s);
      do {
        std::this_thread::sleep_for(100ms);  // polling the API
        status = get(c, "/api/v1/status").value("body", json::object());
      } while (status.value("counts", json::object()).value("frames_localised", 0) < kFrames &&
               std::chrono::steady_clock::now() < until);
      listener.join();
      stream_fixes = fixes;
      if (replayed != 0) {  // also when it did not end in time (no value)
        failure = "the replay failed";
      } else if (status.value("counts", json::object()).value("frames_localised", 0) != kFrames) {
        failure = "frames localised: " + status.dump().substr(0, 300);
      } else {
        flown = true;
      }
    }

    static json get(httplib::Client& c, const std::string& path) {
      const auto r = c.Get(path.c_str());
      return r ? json{{"status", r->status}, {"body", json::parse(r->body, nullptr, false)}} : json();
    }

    ~Flight() {
      if (!node) return;
      node->signal(SIGTERM);
      EXPECT_EQ(node->wait(scaled(20s)), 0) << "the node did not stop cleanly";
    }
  };

  static httplib::Client client() {
    httplib::Client c("127.0.0.1", flight_->port);
    c.set_read_timeout(10, 0);
    return c;
  }

  static std::unique_ptr<Flight> flight_;
};
std::unique_ptr<NodeHttpFlight::Flight> NodeHttpFlight::flight_;

TEST_F(NodeHttpFlight, BeforeTheFirstFrameTheNodeIsAliveAndSaysWhyItIsNotReady) {
  const Flight& f = *flight_;
  EXPECT_EQ(f.livez_before.at("status"), 200);
  EXPECT_TRUE(f.livez_before.at("body").at("alive").get<bool>());
  EXPECT_EQ(f.readyz_before.at("status"), 503);
  EXPECT_FALSE(f.readyz_before.at("body").at("ready").get<bool>());
  EXPECT_EQ(f.readyz_before.at("body").at("failing"), json({"fix_recent", "frames_recent"}));
  EXPECT_EQ(f.healthz_before.at("status"), 503);
  EXPECT_EQ(f.healthz_before.at("body").at("failing").size(), 2u);
  EXPECT_EQ(f.status_before.at("body").at("state"), "initialising");
  EXPECT_TRUE(f.trajectory_before.at("body").at("features").empty());
}

TEST_F(NodeHttpFlight, TheEventStreamCarriesEveryFixStateChangeAndGpsFix) {
  const std::string& stream = flight_->stream;
  const int stream_fixes = flight_->stream_fixes;
  EXPECT_EQ(stream_fixes, kFixes);
  EXPECT_NE(stream.find("event: state\ndata: {\"from\":\"\",\"t_ns\""), std::string::npos) << stream.substr(0, 300);
  EXPECT_NE(stream.find("\"to\":\"registered\""), std::string::npos);
  EXPECT_EQ(stream.rfind("retry: 2000\n\n", 0), 0u) << "the stream opens with the browser's reconnect delay";
  size_t gps_events = 0;
  for (size_t at = stream.find("event: gps\ndata: {"); at != std::string::npos; at = stream.find("event: gps", at + 1)) {
    ++gps_events;
  }
  EXPECT_GE(gps_events, static_cast<size_t>(kFrames - 2)) << "GPS fixes reach the stream too";
  {
    // Each fix event's data is one JSON object with the frame's fields.
    const size_t at = stream.find("event: fix\ndata: ");
    ASSERT_NE(at, std::string::npos);
    const size_t begin = at + std::string("event: fix\ndata: ").size();
    const json event = json::parse(stream.substr(begin, stream.find('\n', begin) - begin));
    EXPECT_TRUE(event.contains("lat") && event.contains("md") && event.contains("state"));
  }
}

TEST_F(NodeHttpFlight, WhileTrackingTheNodeIsReadyAndTheStatusSaysWhatItDid) {
  httplib::Client c = client();
  EXPECT_TRUE(get_json(c, "/readyz", 200).at("ready").get<bool>());
  const json& status = flight_->status;
  EXPECT_EQ(status.at("counts").at("frames_received"), kFrames);
  EXPECT_EQ(status.at("counts").at("gps_fixes"), kFrames);
  EXPECT_EQ(status.at("version"), HOPNAV_VERSION);
  EXPECT_EQ(status.at("configuration").at("namespace"), "uav0");
  EXPECT_EQ(status.at("configuration").at("md_threshold"),
            hopnav::NodeConfig::load(hopnav::test::default_config()).hop.search.distance_threshold);
  const json fix = status.at("last_fix");
  ASSERT_FALSE(fix.is_null());
  const json bounds = status.at("map").at("bounds");
  EXPECT_GT(fix.at("lat").get<double>(), bounds.at("south").get<double>());
  EXPECT_LT(fix.at("lat").get<double>(), bounds.at("north").get<double>());
  EXPECT_GT(fix.at("lon").get<double>(), bounds.at("west").get<double>());
  EXPECT_LT(fix.at("lon").get<double>(), bounds.at("east").get<double>());
  EXPECT_LT(fix.at("gps_distance_m").get<double>(), 100.0);  // the replay's GPS is the truth
  EXPECT_GT(status.at("latency_ms").at("p50").get<double>(), 0.0);

}

TEST_F(NodeHttpFlight, TheTrajectoryIsGeoJsonAndPages) {
  httplib::Client c = client();
  const json bounds = flight_->status.at("map").at("bounds");
  // GeoJSON: [lon, lat], one estimate point per frame with a position, the
  // tracks as LineStrings, GPS points.
  const auto r = c.Get("/api/v1/trajectory");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/geo+json");
  const json geo = json::parse(r->body);
  EXPECT_EQ(geo.at("type"), "FeatureCollection");
  std::map<std::string, int> kinds;
  std::vector<std::int64_t> stamps;
  for (const json& f : geo.at("features")) {
    EXPECT_EQ(f.at("type"), "Feature");
    const std::string kind = f.at("properties").at("kind");
    ++kinds[kind];
    if (f.at("geometry").at("type") == "Point") {
      const json p = f.at("geometry").at("coordinates");
      ASSERT_EQ(p.size(), 2u);
      EXPECT_GT(p[0].get<double>(), bounds.at("west").get<double>());  // longitude first
      EXPECT_LT(p[0].get<double>(), bounds.at("east").get<double>());
      EXPECT_GT(p[1].get<double>(), bounds.at("south").get<double>());
      if (kind == "estimate") {
        stamps.push_back(f.at("properties").at("t_ns"));
        EXPECT_TRUE(f.at("properties").contains("md"));
        EXPECT_TRUE(f.at("properties").contains("state"));
      }
    }
  }
  EXPECT_EQ(kinds["estimate"], kFixes);
  EXPECT_EQ(kinds["estimate_track"], 1);
  EXPECT_EQ(kinds["gps"], kFrames);
  EXPECT_EQ(kinds["gps_track"], 1);
  ASSERT_GT(stamps.size(), 10u);
  // Paging: after a point, at most `limit`.
  const json page = get_json(c, "/api/v1/trajectory?since=" + std::to_string(stamps[9]) + "&limit=3", 200);
  int estimates = 0;
  for (const json& f : page.at("features")) {
    if (f.at("properties").at("kind") == "estimate") {
      ++estimates;
      EXPECT_GT(f.at("properties").at("t_ns").get<std::int64_t>(), stamps[9]);
    }
  }
  EXPECT_EQ(estimates, 3);
  EXPECT_EQ(page.at("next_since"), stamps[12]);

}

TEST_F(NodeHttpFlight, BadRequestsAreJsonErrorsWithTheRightCodes) {
  httplib::Client c = client();
  EXPECT_NE(get_json(c, "/api/v1/trajectory?since=abc", 400).at("error").get<std::string>().find("since"), std::string::npos);
  EXPECT_NE(get_json(c, "/api/v1/trajectory?limit=0", 400).at("error").get<std::string>().find("limit"), std::string::npos);
  get_json(c, "/api/v1/trajectory?limit=99999999999999999999", 400);
  get_json(c, "/api/v1/trajectory?colour=red", 400);
  EXPECT_NE(get_json(c, "/no/such/route", 404).at("error").get<std::string>().find("/no/such/route"), std::string::npos);
  const auto post = c.Post("/api/v1/status", "{}", "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  EXPECT_EQ(post->get_header_value("Allow"), "GET, HEAD");

}

TEST_F(NodeHttpFlight, TheFlightLogIsListedAndReadable) {
  httplib::Client c = client();
  const json flights = get_json(c, "/api/v1/flights", 200).at("flights");
  ASSERT_EQ(flights.size(), 1u);
  EXPECT_TRUE(flights[0].at("current").get<bool>());
  EXPECT_EQ(flights[0].at("fixes"), kFixes);
  EXPECT_EQ(flights[0].at("namespace"), "uav0");
  const std::string flight_url = flights[0].at("url");
  const json flight = get_json(c, flight_url, 200);
  EXPECT_EQ(flight.at("type"), "FeatureCollection");
  EXPECT_EQ(flight.at("flight").at("points"), kFixes);
  EXPECT_EQ(flight.at("flight").at("bad_lines"), 0);
  get_json(c, "/api/v1/flights/flight-19990101T000000Z-1", 404);
  get_json(c, "/api/v1/flights/..%2f..%2fetc", 404);  // decoded to a path: no such route
  get_json(c, "/api/v1/flights/not-a-flight", 400);

}

TEST_F(NodeHttpFlight, VehiclesMapAndMetricsCountTheFlight) {
  httplib::Client c = client();
  const json vehicles = get_json(c, "/api/v1/vehicles", 200).at("vehicles");
  ASSERT_EQ(vehicles.size(), 1u);
  EXPECT_EQ(vehicles[0].at("namespace"), "uav0");
  EXPECT_TRUE(vehicles[0].at("own").get<bool>());
  EXPECT_NEAR(get_json(c, "/api/v1/map", 200).at("px_per_m").get<double>(), 0.1, 1e-9);
  const auto metrics = c.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->status, 200);
  EXPECT_NE(metrics->body.find("hopnav_frames_received_total " + std::to_string(kFrames)), std::string::npos);
  EXPECT_NE(metrics->body.find("hopnav_latency_seconds_count " + std::to_string(kFrames)), std::string::npos);
  EXPECT_NE(metrics->body.find("hopnav_rejected_total{stage=\"localiser\",reason=\"no_attitude_at_frame_time\"} 1"),
            std::string::npos)
      << metrics->body;

}

// XYZ, 256 px PNG, the map's own pixels where it has data.
TEST_F(NodeHttpFlight, TilesAreTheMapsOwnPixels) {
  httplib::Client c = client();
  const json map_doc = get_json(c, "/api/v1/map", 200);
  const json tiles = map_doc.at("tiles");
  const int zoom = tiles.at("native_zoom");
  EXPECT_LE(tiles.at("min_zoom").get<int>(), zoom);
  EXPECT_GE(tiles.at("max_zoom").get<int>(), zoom);
  const hopnav::Map map = hopnav::build_map(hopnav::NodeConfig::load(hopnav::test::default_config()).hop.map);
  const cv::Point2d centre_px(map.width() * 0.4, map.height() * 0.6);
  const hopnav::LatLon centre = map.pixel_to_latlon(centre_px);
  const auto [tx, ty] = hopnav::TileRenderer::tile_of(centre, zoom);
  const std::string tile_path = "/tiles/" + std::to_string(zoom) + "/" + std::to_string(tx) + "/" + std::to_string(ty) + ".png";
  const auto tile = c.Get(tile_path.c_str());
  ASSERT_TRUE(tile);
  ASSERT_EQ(tile->status, 200) << tile->body;
  EXPECT_EQ(tile->get_header_value("Content-Type"), "image/png");
  const cv::Mat png = cv::imdecode(std::vector<uchar>(tile->body.begin(), tile->body.end()), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.cols, 256);
  ASSERT_EQ(png.rows, 256);
  ASSERT_EQ(png.channels(), 4);
  // Where in the tile the point is: invert latlon_of by a fine search.
  double best = 1e9;
  cv::Point at;
  for (int py = 0; py < 256; ++py) {
    for (int px = 0; px < 256; ++px) {
      const hopnav::LatLon p = hopnav::TileRenderer::latlon_of(zoom, tx, ty, px + 0.5, py + 0.5);
      const double d = std::hypot(p.lat - centre.lat, p.lon - centre.lon);
      if (d < best) best = d, at = {px, py};
    }
  }
  const cv::Vec4b value = png.at<cv::Vec4b>(at);
  EXPECT_EQ(value[3], 255);  // opaque: the map has data there
  cv::Mat patch;
  cv::getRectSubPix(map.grey(), {1, 1}, cv::Point2f(centre_px), patch);
  EXPECT_NEAR(value[0], patch.at<uchar>(0, 0), 12) << "tile pixel vs map pixel at the same place";
  const auto again = c.Get(tile_path.c_str());
  ASSERT_TRUE(again);
  EXPECT_EQ(again->body, tile->body);  // cached, identical
  EXPECT_EQ(get_json(c, "/tiles/" + std::to_string(zoom) + "/0/0.png", 404).at("error"), "tile outside the map");
  get_json(c, "/tiles/" + std::to_string(tiles.at("max_zoom").get<int>() + 1) + "/0/0.png", 404);
  get_json(c, "/tiles/abc/1/2.png", 400);
  get_json(c, "/tiles/5/1.png", 400);
  get_json(c, "/tiles/5/1/2.jpg", 400);
  get_json(c, "/tiles/" + std::to_string(zoom) + "/" + std::to_string(1 << zoom) + "/0.png", 400);
  get_json(c, "/tiles/1/-1/0.png", 400);

}

// The dashboard's files, with the security headers, and nothing outside
// web/: no parent folders however spelled, no directory listings.
TEST(NodeHttp, ServesTheDashboardAndNothingOutsideWeb) {
  const int kStaticDomain = hopnav::test::test_domain();
  const std::string log = testing::TempDir() + "node_http_static.log";
  ChildProcess node(hopnav::test::node_command({"--domain", std::to_string(kStaticDomain), "--http-port", "0", "--quiet"}),
                    log);
  const int port = hopnav::test::port_from_log(log, scaled(30s));
  ASSERT_GT(port, 0);
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(10, 0);

  const auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html");
  EXPECT_NE(page->body.find("<title>hopnav"), std::string::npos);
  EXPECT_NE(page->body.find("/vendor/leaflet/leaflet.js"), std::string::npos);
  EXPECT_EQ(page->get_header_value("X-Frame-Options"), "DENY");
  EXPECT_EQ(page->get_header_value("X-Content-Type-Options"), "nosniff");
  EXPECT_EQ(page->get_header_value("Referrer-Policy"), "no-referrer");
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("default-src 'self'"), std::string::npos);
  EXPECT_EQ(page->get_header_value("Cache-Control"), "no-cache");
  const auto script = c.Get("/js/main.js");
  ASSERT_TRUE(script);
  EXPECT_EQ(script->status, 200);
  EXPECT_EQ(script->get_header_value("Content-Type"), "text/javascript");
  const auto leaflet = c.Get("/vendor/leaflet/leaflet.js");
  ASSERT_TRUE(leaflet);
  EXPECT_EQ(leaflet->status, 200) << "web/node_modules/leaflet is missing: scripts/setup.sh installs it";
  EXPECT_EQ(c.Get("/vendor/leaflet/leaflet.css")->get_header_value("Content-Type"), "text/css");
  // The API keeps its routes and headers beside the files.
  EXPECT_EQ(c.Get("/api/v1/status")->get_header_value("X-Frame-Options"), "DENY");

  for (const char* escape : {"/../CMakeLists.txt", "/js/../../CMakeLists.txt", "/%2e%2e/CMakeLists.txt",
                             "/js/%2E%2E/%2E%2E/package.json", "/vendor/leaflet/../../../package.json",
                             "/vendor/leaflet/..%2f..%2f..%2fpackage.json", "/..\\CMakeLists.txt",
                             "/js/%00main.js", "/js/", "/vendor/leaflet/", "/vendor/"}) {
    const auto r = c.Get(escape);
    ASSERT_TRUE(r) << escape;
    EXPECT_EQ(r->status, 404) << escape << ": " << r->body.substr(0, 200);
    EXPECT_EQ(r->body.find("cmake_minimum_required"), std::string::npos) << escape;
    EXPECT_EQ(r->body.find("\"devDependencies\""), std::string::npos) << escape;
  }
  const auto post = c.Post("/", "x", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);  // the page is GET only, as every route
  EXPECT_EQ(post->get_header_value("Allow"), "GET, HEAD");

  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);
}

// With a token configured, only the probes answer without it; scripts send
// it as a bearer header, browsers log in once and carry a cookie.
TEST(NodeHttp, WithATokenOnlyTheProbesAnswerWithoutIt) {
  const int kTokenDomain = hopnav::test::test_domain();
  const std::string token = "s3cret-token-0123456789";
  const std::string config =
      hopnav::test::write_node_config("node_http_token", [&](json& j) { j["http"]["token"] = token; });
  const std::string log = testing::TempDir() + "node_http_token.log";
  ChildProcess node(hopnav::test::node_command({"--config", config, "--domain", std::to_string(kTokenDomain),
                                                "--http-port", "0", "--quiet"}),
                    log);
  const int port = hopnav::test::port_from_log(log, scaled(30s));
  ASSERT_GT(port, 0);
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(10, 0);
  auto status_of = [&](const char* path, const httplib::Headers& headers = {}) {
    const auto r = c.Get(path, headers);
    return r ? r->status : -1;
  };
  EXPECT_EQ(status_of("/livez"), 200);
  EXPECT_EQ(status_of("/readyz"), 503);  // open, and not ready: no frames yet
  for (const char* path : {"/healthz", "/", "/js/main.js", "/api/v1/status", "/api/v1/events", "/api/v1/trajectory",
                           "/api/v1/flights", "/metrics", "/tiles/14/8800/5360.png", "/no/such/route"}) {
    const auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
    EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer realm=\"hopnav\"") << path;
    EXPECT_NE(r->body.find("Authorization: Bearer"), std::string::npos) << path << ": " << r->body;
  }
  EXPECT_EQ(status_of("/api/v1/status", {{"Authorization", "Bearer wrong-token-0123456789"}}), 401);
  EXPECT_EQ(status_of("/api/v1/status", {{"Authorization", "Bearer " + token}}), 200);
  EXPECT_EQ(status_of("/metrics", {{"Authorization", "Bearer " + token}}), 200);
  // The browser's way: /?token= sets the cookie and sends it on to /.
  EXPECT_EQ(status_of("/?token=wrong-token-0123456789"), 401);
  const auto login = c.Get(("/?token=" + token).c_str());
  ASSERT_TRUE(login);
  EXPECT_EQ(login->status, 303);
  EXPECT_EQ(login->get_header_value("Location"), "/");
  const std::string cookie = login->get_header_value("Set-Cookie");
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
  const std::string pair = cookie.substr(0, cookie.find(';'));
  EXPECT_EQ(status_of("/", {{"Cookie", pair}}), 200);
  EXPECT_EQ(status_of("/api/v1/map", {{"Cookie", pair}}), 200);
  // The configuration echo does not print the secret.
  std::ifstream in(log);
  const std::string logged((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(logged.find(token), std::string::npos) << "the token is in the node's log";
  EXPECT_NE(logged.find("\"token\":\"(set)\""), std::string::npos);
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);
}

}  // namespace
