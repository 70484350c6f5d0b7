// hopnav-node: the navigation node. Subscribes to a vehicle's camera, IMU and
// altitude topics (ROS 2 types and names) and publishes its geo-pose, fix and
// registration status; stops cleanly on SIGINT/SIGTERM.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "hopnav/cli/args.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "http/status_server.hpp"
#include "navigation_node.hpp"
#include "node_config_args.hpp"
#include "stop_signal.hpp"

namespace {
constexpr std::int64_t kMaxPort = 65535;
const char* kUsage = R"(usage: hopnav-node [--config FILE] [--domain N] [--ns NAMESPACE] [--http-port P] [--no-http]
                   [--flight-log DIR] [--no-flight-log] [--quiet]

Runs the localiser as a DDS node (Fast DDS, ROS 2 wire conventions):
  in:  rt/<ns>/camera/image_raw (sensor_msgs/Image), rt/<ns>/imu/data
       (sensor_msgs/Imu), rt/<ns>/altitude (mavros_msgs/Altitude),
       rt/<ns>/gps/fix (sensor_msgs/NavSatFix, optional, comparison only)
  out: rt/<ns>/hop/geopose (geographic_msgs/GeoPoseWithCovarianceStamped),
       rt/<ns>/hop/fix (sensor_msgs/NavSatFix), rt/<ns>/hop/status
       (hopnav_msgs/RegistrationStatus)
The configuration (default: config/default.json, the embedded demo map,
namespace uav0) is echoed at start. A line of figures every 5 s. Every fix
is appended to this flight's log (flight_log.directory, or --flight-log DIR),
whose path is printed at start.
)";

constexpr std::chrono::milliseconds kPoll(100);
constexpr std::chrono::seconds kReportEvery(5);

void report(const hopnav::NavigationNode& node) {
  const hopnav::PipelineCounters c = node.counters();
  std::uint64_t dropped = 0;
  for (const auto& [reason, n] : node.dropped_input()) dropped += n;
  std::printf("hopnav-node: frames %llu received, %llu localised, %llu dropped by the queue, %llu bad input samples\n",
              static_cast<unsigned long long>(c.images_received), static_cast<unsigned long long>(c.images_localised),
              static_cast<unsigned long long>(c.images_dropped_queue), static_cast<unsigned long long>(dropped));
  std::fflush(stdout);
}

int run(int argc, char** argv) {
  const hopnav::cli::Args args(argc, argv, {"config", "domain", "ns", "http-port", "no-http", "flight-log", "no-flight-log", "quiet", "help"});
  if (args.has("help")) {
    std::cout << kUsage;
    return 0;
  }
  hopnav::NodeConfig config = hopnav::cli::node_config_from(args);
  config.http.port = static_cast<int>(args.integer("http-port", config.http.port, 0, kMaxPort));
  if (args.has("no-http")) config.http.enabled = false;
  config.http.take_token_from_environment();
  config.hop.flight_log.directory = args.one("flight-log", config.hop.flight_log.directory);
  if (args.has("no-flight-log")) config.hop.flight_log.enabled = false;
  std::printf("hopnav-node: configuration %s\n", config.to_json().dump().c_str());
  const hopnav::Map map = hopnav::build_map(config.hop.map);
  std::printf("hopnav-node: map %d x %d px at %.3f px/m\n", map.width(), map.height(), map.px_per_m());
  hopnav::cli::install_stop_signals();
  hopnav::NavigationNode node(config, map);
  if (node.flight_log()) {
    std::printf("hopnav-node: flight log %s (fsync: %s)\n", node.flight_log()->path().c_str(),
                config.hop.flight_log.fsync.c_str());
  } else {
    std::printf("hopnav-node: flight log off\n");
  }
  std::unique_ptr<hopnav::StatusServer> http;
  if (config.http.enabled) {
    http = std::make_unique<hopnav::StatusServer>(node, map, config.http);
    std::printf("hopnav-node: HTTP on http://%s:%d/ (status: /api/v1/status, health: /readyz)\n",
                config.http.bind_address.c_str(), http->port());
    std::printf("hopnav-node: %s\n", http->dashboard().c_str());
  }
  node.start();
  std::printf("hopnav-node: running on domain %d, namespace '%s'\n", config.node.domain_id,
              config.node.vehicle_namespace.c_str());
  std::fflush(stdout);
  auto last_report = std::chrono::steady_clock::now();
  while (!hopnav::cli::stop_requested()) {
    std::this_thread::sleep_for(kPoll);
    if (http) http->heartbeat();
    if (!args.has("quiet") && std::chrono::steady_clock::now() - last_report >= kReportEvery) {
      report(node);
      last_report = std::chrono::steady_clock::now();
    }
  }
  http.reset();  // no requests while the node winds down
  node.stop();
  report(node);
  for (const auto& [ns, v] : node.vehicles()) {
    std::printf("hopnav-node: vehicle %s: %llu poses, last at t=%.3f s (%.7f, %.7f)\n", ns.c_str(),
                static_cast<unsigned long long>(v.poses), static_cast<double>(v.t_ns) * 1e-9, v.lat, v.lon);
  }
  std::printf("hopnav-node: stopped\n");
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hopnav-node", argc, argv, run); }
