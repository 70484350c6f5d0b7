#pragma once
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "hopnav/geo/map.hpp"
#include "hopnav/geo/tile_renderer.hpp"
#include "http/http_options.hpp"
#include "navigation_node.hpp"

namespace httplib {
class Server;
struct Response;
}  // namespace httplib

namespace hopnav {

// The node's embedded HTTP server (cpp-httplib): health checks, status,
// trajectory, vehicles, map, XYZ map tiles and Prometheus metrics; JSON errors, GET/HEAD
// only, bounded bodies, read/write timeouts. Runs on its own threads; reads
// the node's flight record, never blocks the localiser.
class StatusServer {
 public:
  StatusServer(const NavigationNode& node, const Map& map, const HttpOptions& options);
  ~StatusServer();
  StatusServer(const StatusServer&) = delete;
  StatusServer& operator=(const StatusServer&) = delete;

  // The port bound (useful with port 0: the OS chose one).
  int port() const { return port_; }
  // Where the dashboard is served from, or why it is not: for the node's log.
  const std::string& dashboard() const { return dashboard_; }
  // The process loop calls this; /livez fails when it stops.
  void heartbeat() { last_beat_ns_ = std::chrono::steady_clock::now().time_since_epoch().count(); }

 private:
  void routes();
  void serve_dashboard();
  FlightRecord::Snapshot snapshot() const;
  std::string trajectory_document(std::int64_t since, std::int64_t limit);
  void tile(const std::string& path, httplib::Response& res);
  void events(httplib::Response& res);

  const NavigationNode& node_;
  const Map& map_;
  HttpOptions options_;
  TileRenderer tiles_;
  FlightArchive flights_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = 0;
  std::string dashboard_;
  std::atomic<std::int64_t> last_beat_ns_{0};
  std::atomic<bool> stopping_{false};
  std::atomic<int> event_streams_{0};  // each holds a worker thread: bounded
  struct TrajectoryCache {
    std::mutex mutex;
    bool valid = false;
    std::uint64_t version = 0;
    std::int64_t since = 0, limit = 0;
    std::string body;
  } trajectory_cache_;
};

}  // namespace hopnav
