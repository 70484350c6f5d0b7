#include "hopnav/telemetry/flight_log.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <istream>

#include "hopnav/core/error.hpp"

namespace hopnav {
namespace fs = std::filesystem;
namespace {

constexpr int kFormat = 1;
constexpr const char* kPrefix = "flight-";
constexpr const char* kSuffix = ".ndjson";
constexpr size_t kMaxIdLength = 64;
constexpr size_t kMaxLineBytes = 1 << 16;  // a fix line is ~300 bytes; longer ones are damage

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string utc_now(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, format, &tm);
  return text;
}

double number_field(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : std::nan("");
}

std::string text_field(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// One fix line back into a track point; empty if it is not a valid fix.
std::optional<TrackPoint> parse_fix(const nlohmann::json& j) {
  const auto t = j.find("t_ns");
  if (t == j.end() || !t->is_number_integer()) return std::nullopt;
  TrackPoint p;
  p.t_ns = t->get<std::int64_t>();
  p.position = {number_field(j, "lat"), number_field(j, "lon")};
  if (!(std::abs(p.position.lat) <= 90.0 && std::abs(p.position.lon) <= 180.0)) return std::nullopt;
  p.has_position = true;
  p.state = text_field(j, "state");
  if (p.state.empty()) return std::nullopt;
  p.sigma_m = number_field(j, "sigma_m");
  p.md = number_field(j, "md");
  p.psr = number_field(j, "psr");
  p.level = text_field(j, "level");
  // Logs written before the field existed read as false.
  const auto searching = j.find("global_search_running");
  p.global_search_running = searching != j.end() && searching->is_boolean() && searching->get<bool>();
  p.gps_distance_m = number_field(j, "gps_distance_m");
  return p;
}

}  // namespace

FlightLog::FlightLog(const FlightLogOptions& options, const nlohmann::json& about)
    : options_(options), file_(nullptr, &std::fclose), last_sync_(std::chrono::steady_clock::now()) {
  std::error_code ec;
  fs::create_directories(options_.directory, ec);
  if (!fs::is_directory(options_.directory)) {
    throw Error("flight log: cannot create folder " + options_.directory + (ec ? ": " + ec.message() : ""));
  }
  const std::string name = kPrefix + utc_now("%Y%m%dT%H%M%SZ") + "-" + std::to_string(::getpid()) + kSuffix;
  path_ = (fs::path(options_.directory) / name).string();
  file_.reset(std::fopen(path_.c_str(), "wx"));  // never over another flight
  if (!file_) throw Error("flight log: cannot create " + path_);
  nlohmann::json header = {{"type", "flight"}, {"format", kFormat}, {"started_utc", utc_now("%Y-%m-%dT%H:%M:%SZ")}};
  if (about.is_object()) header.update(about);
  write_line(header.dump());
  ::fsync(fileno(file_.get()));  // the file exists on disk from the start
}

FlightLog::~FlightLog() {
  if (file_) ::fsync(fileno(file_.get()));
}

void FlightLog::append(const TrackPoint& p) {
  const double variance = p.sigma_m * p.sigma_m;
  const nlohmann::json line = {{"type", "fix"},
                               {"t_ns", p.t_ns},
                               {"state", p.state},
                               {"lat", p.position.lat},
                               {"lon", p.position.lon},
                               {"sigma_m", number_or_null(p.sigma_m)},
                               {"covariance_enu_m2", {number_or_null(variance), 0.0, 0.0, number_or_null(variance)}},
                               {"md", number_or_null(p.md)},
                               {"psr", number_or_null(p.psr)},
                               {"level", p.level},
                               {"global_search_running", p.global_search_running},
                               {"gps_distance_m", number_or_null(p.gps_distance_m)}};
  write_line(line.dump());
  const auto now = std::chrono::steady_clock::now();
  const bool sync = options_.fsync == "every_fix" ||
                    (options_.fsync == "interval" &&
                     now - last_sync_ >= std::chrono::duration<double>(options_.fsync_interval_s));
  if (sync) {
    if (::fsync(fileno(file_.get())) != 0) ++write_errors_;
    last_sync_ = now;
  }
}

void FlightLog::write_line(const std::string& line) {
  const bool ok = std::fwrite(line.data(), 1, line.size(), file_.get()) == line.size() &&
                  std::fputc('\n', file_.get()) != EOF && std::fflush(file_.get()) == 0;
  if (ok) {
    ++lines_;
  } else {
    ++write_errors_;
    std::clearerr(file_.get());
  }
}

FlightLogContents parse_flight_log(const std::string& id, std::istream& in, size_t max_points) {
  FlightLogContents c;
  c.id = id;
  std::vector<TrackPoint> all;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const bool was_first = first;
    first = false;
    if (line.size() > kMaxLineBytes) {
      ++c.bad_lines;
      continue;
    }
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      ++c.bad_lines;
      continue;
    }
    const std::string type = text_field(j, "type");
    if (type == "flight" && was_first) {
      c.about = j;
    } else if (type == "fix") {
      auto p = parse_fix(j);
      if (!p) {
        ++c.bad_lines;
        continue;
      }
      ++c.fixes;
      all.push_back(std::move(*p));
    } else {
      ++c.bad_lines;
    }
  }
  if (max_points == 0 || all.size() <= max_points) {
    c.points = std::move(all);
  } else if (max_points == 1) {
    c.points = {all.back()};
  } else {
    // Evenly thinned, both ends kept.
    c.points.reserve(max_points);
    const double step = static_cast<double>(all.size() - 1) / static_cast<double>(max_points - 1);
    for (size_t k = 0; k < max_points; ++k) {
      c.points.push_back(all[std::min(all.size() - 1, static_cast<size_t>(std::llround(step * static_cast<double>(k))))]);
    }
  }
  return c;
}

bool valid_flight_id(const std::string& id) {
  const std::string prefix = kPrefix;
  if (id.size() <= prefix.size() || id.size() > kMaxIdLength || id.compare(0, prefix.size(), prefix) != 0) return false;
  return std::all_of(id.begin(), id.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '-';
  });
}

FlightArchive::FlightArchive(std::string directory, size_t max_points_per_flight)
    : directory_(std::move(directory)), max_points_(max_points_per_flight) {}

std::shared_ptr<const FlightLogContents> FlightArchive::load(const std::string& id) const {
  const fs::path file = fs::path(directory_) / (id + kSuffix);
  std::error_code ec;
  const auto bytes = fs::file_size(file, ec);
  if (ec) return nullptr;
  const auto mtime = fs::last_write_time(file, ec).time_since_epoch().count();
  if (ec) return nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = cache_.find(id);
    if (it != cache_.end() && it->second.bytes == bytes && it->second.mtime == mtime) return it->second.contents;
  }
  std::ifstream in(file);
  if (!in) return nullptr;
  // Parsed outside the lock: a long flight takes a while, other requests go on.
  auto contents = std::make_shared<const FlightLogContents>(parse_flight_log(id, in, max_points_));
  std::lock_guard<std::mutex> lock(mutex_);
  cache_[id] = {bytes, mtime, contents};
  return contents;
}

std::vector<FlightArchive::Summary> FlightArchive::list(size_t max_flights) const {
  std::vector<std::string> ids;
  std::error_code ec;
  for (fs::directory_iterator it(directory_, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    if (p.extension() != kSuffix || !it->is_regular_file(ec)) continue;
    const std::string id = p.stem().string();
    if (valid_flight_id(id)) ids.push_back(id);
  }
  // Names start with the UTC start time: newest first is reverse order.
  std::sort(ids.rbegin(), ids.rend());
  if (ids.size() > max_flights) ids.resize(max_flights);
  std::vector<Summary> out;
  for (const std::string& id : ids) {
    const auto c = load(id);
    if (!c) continue;
    Summary s{id, c->about, c->fixes, c->bad_lines, 0, 0, 0};
    if (!c->points.empty()) s.first_t_ns = c->points.front().t_ns, s.last_t_ns = c->points.back().t_ns;
    s.bytes = fs::file_size(fs::path(directory_) / (id + kSuffix), ec);
    out.push_back(std::move(s));
  }
  return out;
}

std::optional<FlightLogContents> FlightArchive::read(const std::string& id) const {
  if (!valid_flight_id(id)) return std::nullopt;
  const auto c = load(id);
  if (!c) return std::nullopt;
  return *c;
}

}  // namespace hopnav
