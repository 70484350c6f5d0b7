#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hopnav/config/flight_log_options.hpp"
#include "hopnav/telemetry/flight_record.hpp"

namespace hopnav {

// The flight log: every positioned frame of a flight appended to a file as
// it is produced, one JSON object per line (NDJSON), so that nothing
// published is lost when the node dies and earlier flights can be shown
// again. The first line describes the flight:
//   {"type":"flight","format":1,"started_utc":"2026-12-13T11:40:00Z",...}
// then one line per fix:
//   {"type":"fix","t_ns":..,"state":"registered","lat":..,"lon":..,"sigma_m":..,
//    "covariance_enu_m2":[ee,en,ne,nn],"md":..,"psr":..,"level":"coarse","gps_distance_m":..}
class FlightLog {
 public:
  // Opens a new file "flight-<UTC start>-<pid>.ndjson" in the options'
  // folder (created if missing) and writes the header line with `about`'s
  // members added. Throws Error when the folder or file cannot be written.
  FlightLog(const FlightLogOptions& options, const nlohmann::json& about);
  ~FlightLog();
  FlightLog(const FlightLog&) = delete;
  FlightLog& operator=(const FlightLog&) = delete;

  // One line, flushed to the operating system before it returns (and forced
  // to the disk as the fsync policy says). A failed write is counted, never
  // thrown: the flight goes on.
  void append(const TrackPoint& p);

  const std::string& path() const { return path_; }
  std::uint64_t lines() const { return lines_; }
  std::uint64_t write_errors() const { return write_errors_; }

 private:
  void write_line(const std::string& line);

  FlightLogOptions options_;
  std::string path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::chrono::steady_clock::time_point last_sync_;
  std::atomic<std::uint64_t> lines_{0}, write_errors_{0};  // read by status pages
};

// A flight log read back. Damaged lines (a crash mid-line, a full disk) are
// skipped and counted.
struct FlightLogContents {
  std::string id;            // the file name without ".ndjson"
  nlohmann::json about;      // the header line (null if missing or damaged)
  std::vector<TrackPoint> points;
  std::uint64_t fixes = 0;   // all fix lines read, before any thinning
  std::uint64_t bad_lines = 0;
};

// Parses a flight log's text. At most `max_points` points are kept, evenly
// thinned (the first and the last always kept).
FlightLogContents parse_flight_log(const std::string& id, std::istream& in, size_t max_points);

// Whether `id` can name a flight log ("flight-", then letters, digits and
// dashes): what the HTTP API accepts, so no path can be spelled with it.
bool valid_flight_id(const std::string& id);

// The flight logs of a folder, newest first, read on demand and cached by
// size and modification time (a file still being written is re-read when
// it grew). Thread-safe.
class FlightArchive {
 public:
  struct Summary {
    std::string id;
    nlohmann::json about;
    std::uint64_t fixes = 0, bad_lines = 0;
    std::int64_t first_t_ns = 0, last_t_ns = 0;
    std::uintmax_t bytes = 0;
  };

  FlightArchive(std::string directory, size_t max_points_per_flight);

  std::vector<Summary> list(size_t max_flights) const;
  // The flight `id`, or nothing if there is no such log.
  std::optional<FlightLogContents> read(const std::string& id) const;

 private:
  struct Cached {
    std::uintmax_t bytes = 0;
    std::int64_t mtime = 0;
    std::shared_ptr<const FlightLogContents> contents;
  };
  std::shared_ptr<const FlightLogContents> load(const std::string& id) const;

  std::string directory_;
  size_t max_points_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, Cached> cache_;
};

}  // namespace hopnav
