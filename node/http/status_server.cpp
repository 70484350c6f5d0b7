#include "http/status_server.hpp"

#include <filesystem>
#include <map>

#include "hopnav/core/error.hpp"
#include "hopnav/core/thread_niceness.hpp"
#include "http/access.hpp"
#include "http/api_documents.hpp"
#include "http/api_routes.hpp"
// Last: it pulls in <resolv.h>, whose _res macro breaks Eigen headers after it.
#include <httplib.h>

namespace hopnav {
namespace {
// /livez fails when the process loop has not beaten for this long.
constexpr std::chrono::seconds kLivenessTimeout(3);
constexpr const char* kJson = "application/json";

// The request workers run at nice 10, below the rest of the node: under
// a flood of requests the localiser thread still gets the CPU first (with
// equal priorities, 12,000 status requests/s on this 2-core machine cost 60
// of 1,440 frames at 30 Hz; README "Reliability").
constexpr int kWorkerNiceness = 10;

class LowPriorityWorkers : public httplib::TaskQueue {
 public:
  explicit LowPriorityWorkers(size_t threads) : pool_(threads) {}
  void enqueue(std::function<void()> fn) override {
    pool_.enqueue([fn = std::move(fn)] {
      // Set once for each worker (the nice value is the thread's own).
      static thread_local const bool lowered = hopnav::set_this_thread_niceness(kWorkerNiceness);
      (void)lowered;
      fn();
    });
  }
  void shutdown() override { pool_.shutdown(); }

 private:
  httplib::ThreadPool pool_;
};

void send_json(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump(), kJson);
  res.set_header("Cache-Control", "no-store");  // live state
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, status, {{"error", message}, {"status", status}});
}

// On every response: no MIME sniffing, no framing by other sites, no
// referrer leaks, and a page that loads nothing from elsewhere (Leaflet sets
// element styles from script, which CSP does not restrict; its CSS uses
// data: images).
const httplib::Headers kSecurityHeaders = {
    {"X-Content-Type-Options", "nosniff"},
    {"X-Frame-Options", "DENY"},
    {"Referrer-Policy", "no-referrer"},
    {"Content-Security-Policy",
     "default-src 'self'; img-src 'self' data:; style-src 'self' 'unsafe-inline'; object-src 'none'; "
     "base-uri 'none'; frame-ancestors 'none'"}};
}  // namespace

StatusServer::StatusServer(const NavigationNode& node, const Map& map, const HttpOptions& options)
    : node_(node),
      map_(map),
      options_(options),
      tiles_(map),
      flights_(node.config().hop.flight_log.directory, static_cast<size_t>(options.max_trajectory_points)),
      server_(std::make_unique<httplib::Server>()) {
  heartbeat();
  // httplib takes ownership of the queue it is given.
  server_->new_task_queue = [threads = options_.threads] { return new LowPriorityWorkers(static_cast<size_t>(threads)); };
  server_->set_read_timeout(std::chrono::duration<double>(options_.read_timeout_s));
  server_->set_write_timeout(std::chrono::duration<double>(options_.write_timeout_s));
  server_->set_payload_max_length(static_cast<size_t>(options_.max_body_bytes));
  // Small answers go out at once: without it, headers and body leave in two
  // segments and the second waits for the client's delayed ACK (~40 ms a
  // request: 146 requests/s measured with wrk, README "Reliability").
  server_->set_tcp_nodelay(true);
  server_->set_keep_alive_max_count(static_cast<size_t>(options_.keep_alive_requests));
  server_->set_default_headers(kSecurityHeaders);
  routes();
  serve_dashboard();
  port_ = options_.port == 0 ? server_->bind_to_any_port(options_.bind_address)
                             : (server_->bind_to_port(options_.bind_address, options_.port) ? options_.port : -1);
  if (port_ < 0) {
    throw Error("http: cannot listen on " + options_.bind_address + ":" + std::to_string(options_.port));
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
}

StatusServer::~StatusServer() {
  stopping_ = true;  // event streams end within one wait
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

std::string StatusServer::trajectory_document(std::int64_t since, std::int64_t limit) {
  // Dashboards poll the same pages: the last document built is reused until
  // the record changes (a frame or a GPS fix), instead of rebuilding it for
  // every request (README "Reliability": 975 requests/s before, under wrk).
  const auto& record = node_.record();
  const std::uint64_t version = record.version();
  {
    std::lock_guard<std::mutex> lock(trajectory_cache_.mutex);
    const auto& c = trajectory_cache_;
    if (c.valid && c.version == version && c.since == since && c.limit == limit) return c.body;
  }
  const std::string body =
      api::trajectory(record.track(since, static_cast<size_t>(limit)), record.gps(since, static_cast<size_t>(limit))).dump();
  std::lock_guard<std::mutex> lock(trajectory_cache_.mutex);
  auto& c = trajectory_cache_;
  c.valid = true;
  c.version = version;
  c.since = since;
  c.limit = limit;
  c.body = body;
  return body;
}

FlightRecord::Snapshot StatusServer::snapshot() const {
  FlightRecord::Snapshot s = node_.record().snapshot();
  s.input_dropped = node_.dropped_input();  // with the samples malformed on the wire
  return s;
}

void StatusServer::serve_dashboard() {
  namespace fs = std::filesystem;
  const fs::path root(options_.web_root);
  const fs::path pages = root / "static", leaflet = root / "node_modules" / "leaflet" / "dist";
  if (options_.web_root.empty()) {
    dashboard_ = "dashboard off (http.web_root is empty)";
    return;
  }
  // cpp-httplib's mount points refuse paths with ".." segments and serve
  // index.html for a directory, never a listing.
  if (!fs::is_directory(pages) || !server_->set_mount_point("/", pages.string())) {
    dashboard_ = "dashboard not served: no folder " + pages.string();
    return;
  }
  if (!fs::is_directory(leaflet) || !server_->set_mount_point("/vendor/leaflet", leaflet.string())) {
    dashboard_ = "dashboard without Leaflet: no folder " + leaflet.string() + " (scripts/setup.sh installs it)";
    return;
  }
  server_->set_file_extension_and_mimetype_mapping("js", "text/javascript");
  server_->set_file_extension_and_mimetype_mapping("map", "application/json");
  // The page is small and changes with the node's version: always revalidated.
  server_->set_file_request_handler(
      [](const httplib::Request&, httplib::Response& res) { res.set_header("Cache-Control", "no-cache"); });
  dashboard_ = "dashboard at / from " + pages.string();
}

void StatusServer::tile(const std::string& path, httplib::Response& res) {
  const api::TilePath t = api::parse_tile_path(path);
  if (!t.error.empty()) return send_error(res, 400, t.error);
  const int zi = t.z, xi = t.x, yi = t.y;
  if (zi < tiles_.min_zoom() || zi > tiles_.max_zoom()) {
    return send_error(res, 404, "zoom " + std::to_string(zi) + " outside " + std::to_string(tiles_.min_zoom()) + ".." +
                                    std::to_string(tiles_.max_zoom()));
  }
  if (!tiles_.valid(zi, xi, yi)) return send_error(res, 400, "tile x/y outside the zoom level's 2^z grid");
  const auto png = tiles_.png(zi, xi, yi);
  if (!png) return send_error(res, 404, "tile outside the map");
  res.set_content(*png, "image/png");
  res.set_header("Cache-Control", "public, max-age=3600");
}

void StatusServer::events(httplib::Response& res) {
  // An event stream holds a worker thread for as long as it is open: at most
  // half of them, so status and health checks always get through.
  if (event_streams_.fetch_add(1) >= std::max(1, options_.threads / 2)) {
    --event_streams_;
    res.set_header("Retry-After", "5");
    return send_error(res, 503, "too many event streams open");
  }
  struct StreamState {
    std::uint64_t frames_seen = 0;
    std::int64_t last_t_ns = -1, last_gps_t_ns = -1;
    bool started = false;
    std::string last_state;
    std::chrono::steady_clock::time_point last_write = std::chrono::steady_clock::now();
  };
  auto state = std::make_shared<StreamState>();
  state->frames_seen = node_.record().frames_recorded();
  const auto latest = snapshot().last;
  if (latest) state->last_t_ns = latest->t_ns, state->last_state = latest->state;
  const auto gps = node_.record().gps(-1, SIZE_MAX);
  if (!gps.empty()) state->last_gps_t_ns = gps.back().t_ns;
  res.set_header("Cache-Control", "no-store");
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, state](size_t, httplib::DataSink& sink) {
        constexpr std::chrono::milliseconds kWait(1000);
        constexpr std::chrono::seconds kKeepAlive(15);
        constexpr size_t kBatch = 1000;
        if (stopping_) return false;
        constexpr int kRetryMs = 2000;  // how soon a browser reconnects after the node went away
        std::string out;
        if (!state->started) {
          // Sent at once: the browser's EventSource reports the stream open.
          out = "retry: " + std::to_string(kRetryMs) + "\n\n";
          state->started = true;
          return sink.write(out.data(), out.size());
        }
        state->frames_seen = node_.record().wait_for_frames_after(state->frames_seen, kWait);
        for (const TrackPoint& p : node_.record().track(state->last_t_ns, kBatch)) {
          if (p.state != state->last_state) {
            out += "event: state\ndata: " +
                   nlohmann::json({{"t_ns", p.t_ns}, {"from", state->last_state}, {"to", p.state}}).dump() + "\n\n";
            state->last_state = p.state;
          }
          if (p.has_position && p.state != "rejected") {
            out += "event: fix\ndata: " + api::frame_event(p).dump() + "\n\n";
          }
          state->last_t_ns = p.t_ns;
        }
        for (const GpsPoint& g : node_.record().gps(state->last_gps_t_ns, kBatch)) {
          out += "event: gps\ndata: " + api::gps_event(g).dump() + "\n\n";
          state->last_gps_t_ns = g.t_ns;
        }
        const auto now = std::chrono::steady_clock::now();
        if (out.empty() && now - state->last_write > kKeepAlive) out = ": keep-alive\n\n";
        if (!out.empty()) {
          if (!sink.write(out.data(), out.size())) return false;
          state->last_write = now;
        }
        return sink.is_writable() && !stopping_;
      },
      [this](bool) { --event_streams_; });
}

void StatusServer::routes() {
  httplib::Server& s = *server_;
  // Before any route or file: the bearer token, when one is configured.
  s.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    using Handled = httplib::Server::HandlerResponse;
    const std::string& token = options_.token;
    if (token.empty()) return Handled::Unhandled;
    if (req.path == "/" && req.has_param("token")) {
      // A browser's login: the token becomes a cookie (sent with the event
      // stream and tiles too) and leaves the address bar.
      if (!api::same_secret(req.get_param_value("token"), token)) {
        send_error(res, 401, "wrong token");
        return Handled::Handled;
      }
      res.status = 303;
      res.set_header("Location", "/");
      res.set_header("Set-Cookie", std::string(api::kTokenCookie) + "=" + token + "; Path=/; HttpOnly; SameSite=Strict");
      return Handled::Handled;
    }
    const api::Access access =
        api::check_access({req.path, req.get_header_value("Authorization"), req.get_header_value("Cookie")}, token);
    if (access == api::Access::missing_token || access == api::Access::wrong_token) {
      res.set_header("WWW-Authenticate", "Bearer realm=\"hopnav\"");
      send_error(res, 401,
                 access == api::Access::wrong_token
                     ? "wrong token"
                     : "this node needs its token: 'Authorization: Bearer <token>', or open /?token=<token> in a browser");
      return Handled::Handled;
    }
    return Handled::Unhandled;
  });
  std::map<std::string, httplib::Server::Handler> handlers;
  handlers["/livez"] = [this](const httplib::Request&, httplib::Response& res) {
    const auto age = std::chrono::steady_clock::now().time_since_epoch() -
                     std::chrono::steady_clock::duration(last_beat_ns_.load());
    const bool alive = age < kLivenessTimeout;
    send_json(res, alive ? 200 : 503,
              {{"alive", alive}, {"seconds_since_loop", std::chrono::duration<double>(age).count()}});
  };
  auto ready = [this](const httplib::Request&, httplib::Response& res) {
    bool ok = false;
    const nlohmann::json body = api::readiness(snapshot(), options_, &ok);
    send_json(res, ok ? 200 : 503, body);
  };
  handlers["/readyz"] = ready;
  handlers["/healthz"] = ready;
  handlers["/api/v1/status"] = [this](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, api::status(snapshot(), node_.config(), map_));
  };
  handlers["/api/v1/map"] = [this](const httplib::Request&, httplib::Response& res) {
    nlohmann::json j = api::map_info(node_.config(), map_);
    j["tiles"] = {{"url", "/tiles/{z}/{x}/{y}.png"},
                  {"min_zoom", tiles_.min_zoom()},
                  {"max_zoom", tiles_.max_zoom()},
                  {"native_zoom", tiles_.native_zoom()},
                  {"tile_size", TileRenderer::kTileSize}};
    send_json(res, 200, j);
  };
  handlers["/tiles/{z}/{x}/{y}.png"] = [this](const httplib::Request& req, httplib::Response& res) { tile(req.matches[1], res); };
  handlers["/api/v1/events"] = [this](const httplib::Request&, httplib::Response& res) { events(res); };
  handlers["/api/v1/vehicles"] = [this](const httplib::Request&, httplib::Response& res) {
    send_json(res, 200, api::vehicles(node_.vehicles(), node_.config().node.vehicle_namespace));
  };
  handlers["/api/v1/trajectory"] = [this](const httplib::Request& req, httplib::Response& res) {
    const api::TrajectoryQuery q = api::parse_trajectory_query(req.params, options_.max_trajectory_points);
    if (!q.error.empty()) return send_error(res, 400, q.error);
    const std::int64_t since = q.since, limit = q.limit;
    res.set_content(trajectory_document(since, limit), "application/geo+json");
  };
  auto current_flight = [this] {
    const FlightLog* log = node_.flight_log();
    return log ? std::filesystem::path(log->path()).stem().string() : std::string();
  };
  handlers["/api/v1/flights"] = [this, current_flight](const httplib::Request&, httplib::Response& res) {
    const auto list = flights_.list(static_cast<size_t>(node_.config().hop.flight_log.max_listed_flights));
    send_json(res, 200, api::flights(list, current_flight()));
  };
  handlers["/api/v1/flights/{id}"] = [this, current_flight](const httplib::Request& req, httplib::Response& res) {
    const std::string id = req.matches[1];
    if (!valid_flight_id(id)) return send_error(res, 400, "not a flight id: " + id);
    const auto contents = flights_.read(id);
    if (!contents) return send_error(res, 404, "no flight " + id);
    res.set_content(api::flight(*contents, id == current_flight()).dump(), "application/geo+json");
  };
  handlers["/metrics"] = [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(api::metrics(snapshot()), "text/plain; version=0.0.4");
  };
  handlers["/api/v1/openapi.json"] = [](const httplib::Request&, httplib::Response& res) {
    res.set_content(api::openapi_document(), "application/json");
  };
  // Only GET/HEAD exist; anything else on a known path is 405, unknown paths 404.
  auto not_allowed = [](const httplib::Request&, httplib::Response& res) {
    res.set_header("Allow", "GET, HEAD");
    send_error(res, 405, "method not allowed");
  };
  // The route table decides what is served: a route without a handler, or a
  // handler without a route, is a programming error caught at start-up.
  for (const api::Route& r : api::routes()) {
    const auto it = handlers.find(r.path);
    if (it == handlers.end()) throw Error(std::string("http: no handler for ") + r.path);
    s.Get(r.pattern, it->second);
    s.Post(r.pattern, not_allowed);
    s.Put(r.pattern, not_allowed);
    s.Delete(r.pattern, not_allowed);
    s.Patch(r.pattern, not_allowed);
    handlers.erase(it);
  }
  if (!handlers.empty()) throw Error("http: handler for " + handlers.begin()->first + " is not in the route table");
  // The dashboard's files are GET only too.
  for (const char* pattern : {"/", "/index.html", "/dashboard.css", R"(/js/.*)", R"(/vendor/leaflet/.*)"}) {
    s.Post(pattern, not_allowed);
    s.Put(pattern, not_allowed);
    s.Delete(pattern, not_allowed);
    s.Patch(pattern, not_allowed);
  }
  // Errors without a body of their own (no route, an oversized request) get one.
  s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    send_error(res, res.status, res.status == 404 ? "no route " + req.path : "request failed");
  });
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr e) {
    std::string what = "internal error";
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      what = x.what();
    } catch (...) {
    }
    send_error(res, 500, what);
  });
}

}  // namespace hopnav
