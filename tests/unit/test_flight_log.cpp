// The flight log: what is appended is read back, damage is skipped and
// counted, the archive lists flights newest first and never names a path.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "hopnav/core/error.hpp"
#include "hopnav/telemetry/flight_log.hpp"
#include "support/test_data.hpp"

namespace fs = std::filesystem;

namespace {

hopnav::TrackPoint fix(int k, const std::string& state = "registered") {
  hopnav::TrackPoint p;
  p.t_ns = 2000000000LL * k + 50000000;
  p.has_position = true;
  p.position = {52.78 + 1e-4 * k, 12.65 + 2e-4 * k};
  p.sigma_m = 10.0 + k;
  p.state = state;
  p.md = 0.2 + 0.001 * k;
  p.psr = 3.5;
  p.level = "coarse";
  p.gps_distance_m = k % 2 ? 12.5 : std::nan("");
  return p;
}

std::string fresh_dir(const std::string& name) {
  const std::string dir = testing::TempDir() + "flight_log_" + name;
  fs::remove_all(dir);
  return dir;
}

hopnav::FlightLogOptions options_in(const std::string& dir, const std::string& fsync = "every_fix") {
  hopnav::FlightLogOptions o;
  o.directory = dir;
  o.fsync = fsync;
  return o;
}

using hopnav::test::text_of;

}  // namespace

TEST(FlightLog, WhatIsAppendedIsReadBackLineByLine) {
  const std::string dir = fresh_dir("round_trip");
  std::string path;
  {
    hopnav::FlightLog log(options_in(dir), {{"namespace", "uav0"}});
    path = log.path();
    EXPECT_EQ(fs::path(path).parent_path(), fs::path(dir));
    EXPECT_TRUE(hopnav::valid_flight_id(fs::path(path).stem().string())) << path;
    for (int k = 0; k < 5; ++k) log.append(fix(k, k == 3 ? "predicted" : "registered"));
    EXPECT_EQ(log.lines(), 6u);  // the header and five fixes
    EXPECT_EQ(log.write_errors(), 0u);
    // Flushed per line: readable while the flight goes on.
    std::ifstream in(path);
    const auto live = hopnav::parse_flight_log("live", in, 0);
    EXPECT_EQ(live.points.size(), 5u);
  }
  std::ifstream in(path);
  const auto c = hopnav::parse_flight_log(fs::path(path).stem().string(), in, 0);
  EXPECT_EQ(c.about.at("namespace"), "uav0");
  EXPECT_EQ(c.about.at("type"), "flight");
  EXPECT_FALSE(c.about.at("started_utc").get<std::string>().empty());
  ASSERT_EQ(c.points.size(), 5u);
  EXPECT_EQ(c.bad_lines, 0u);
  for (int k = 0; k < 5; ++k) {
    const auto& p = c.points[static_cast<size_t>(k)];
    const auto want = fix(k, k == 3 ? "predicted" : "registered");
    EXPECT_EQ(p.t_ns, want.t_ns);
    EXPECT_DOUBLE_EQ(p.position.lat, want.position.lat);
    EXPECT_DOUBLE_EQ(p.position.lon, want.position.lon);
    EXPECT_DOUBLE_EQ(p.sigma_m, want.sigma_m);
    EXPECT_DOUBLE_EQ(p.md, want.md);
    EXPECT_EQ(p.state, want.state);
    EXPECT_EQ(std::isnan(p.gps_distance_m), std::isnan(want.gps_distance_m));
  }
  // The covariance travels as ENU m², ROS style.
  EXPECT_NE(text_of(path).find("\"covariance_enu_m2\":[100.0,0.0,0.0,100.0]"), std::string::npos);
}

TEST(FlightLog, DamagedLinesAreSkippedAndCounted) {
  std::stringstream text;
  text << R"({"type":"flight","format":1,"started_utc":"2026-12-13T11:40:00Z"})" << '\n'
       << R"({"type":"fix","t_ns":1,"state":"registered","lat":52.7,"lon":12.6,"sigma_m":10})" << '\n'
       << "not json at all\n"
       << R"({"type":"fix","t_ns":"2","state":"registered","lat":52.7,"lon":12.6})" << '\n'   // t_ns a string
       << R"({"type":"fix","t_ns":3,"state":"registered","lat":95.0,"lon":12.6})" << '\n'     // no such latitude
       << R"({"type":"fix","t_ns":4,"lat":52.7,"lon":12.6})" << '\n'                         // no state
       << R"({"type":"gossip"})" << '\n'
       << R"([1,2,3])" << '\n'
       << std::string(70000, 'x') << '\n'
       << R"({"type":"fix","t_ns":5,"state":"predicted","lat":52.71,"lon":12.61,"sigma_m":12})" << '\n'
       << R"({"type":"fix","t_ns":6,"state":"regis)";  // cut by a crash mid-line
  const auto c = hopnav::parse_flight_log("damaged", text, 0);
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[0].t_ns, 1);
  EXPECT_EQ(c.points[1].t_ns, 5);
  EXPECT_EQ(c.bad_lines, 8u);
  EXPECT_EQ(c.fixes, 2u);
}

TEST(FlightLog, LongFlightsAreThinnedEvenlyKeepingBothEnds) {
  std::stringstream text;
  for (int k = 0; k < 1001; ++k) {
    text << R"({"type":"fix","t_ns":)" << k << R"(,"state":"registered","lat":52.7,"lon":12.6})" << '\n';
  }
  const auto c = hopnav::parse_flight_log("long", text, 11);
  ASSERT_EQ(c.points.size(), 11u);
  EXPECT_EQ(c.fixes, 1001u);
  for (size_t k = 0; k < 11; ++k) EXPECT_EQ(c.points[k].t_ns, static_cast<std::int64_t>(100 * k));
}

TEST(FlightLog, IdsCannotSpellAPath) {
  EXPECT_TRUE(hopnav::valid_flight_id("flight-20261213T114000Z-4242"));
  for (const char* bad : {"", "flight-", "../flight-1", "flight-1/../../etc", "flight-1.ndjson", "flight-1%2f",
                          "other-1", "flight-\\1"}) {
    EXPECT_FALSE(hopnav::valid_flight_id(bad)) << bad;
  }
  EXPECT_FALSE(hopnav::valid_flight_id("flight-" + std::string(80, '1')));
}

TEST(FlightLog, ArchiveListsFlightsNewestFirstAndSeesAFlightGrow) {
  const std::string dir = fresh_dir("archive");
  fs::create_directories(dir);
  std::ofstream(dir + "/flight-20261201T100000Z-1.ndjson")
      << R"({"type":"flight","format":1,"started_utc":"2026-12-01T10:00:00Z","namespace":"uav0"})" << '\n'
      << R"({"type":"fix","t_ns":1,"state":"registered","lat":52.7,"lon":12.6})" << '\n';
  std::ofstream(dir + "/notes.txt") << "not a flight\n";
  std::ofstream(dir + "/flight-..-1.ndjson") << "{}\n";  // a name no id can have
  hopnav::FlightLog log(options_in(dir, "never"), {{"namespace", "uav1"}});
  log.append(fix(1));
  hopnav::FlightArchive archive(dir, 100);
  auto list = archive.list(10);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0].id, fs::path(log.path()).stem().string());  // this flight: the newest
  EXPECT_EQ(list[0].fixes, 1u);
  EXPECT_EQ(list[1].id, "flight-20261201T100000Z-1");
  EXPECT_EQ(list[1].about.at("namespace"), "uav0");
  EXPECT_EQ(archive.list(1).size(), 1u);
  // The flight goes on: the archive reads it again when it grew.
  log.append(fix(2));
  log.append(fix(3));
  EXPECT_EQ(archive.list(10)[0].fixes, 3u);
  const auto read = archive.read(list[0].id);
  ASSERT_TRUE(read);
  EXPECT_EQ(read->points.size(), 3u);
  EXPECT_FALSE(archive.read("flight-19990101T000000Z-1"));
  EXPECT_FALSE(archive.read("../../etc/passwd"));
}

TEST(FlightLog, AFolderThatCannotBeWrittenIsAClearError) {
  const std::string file = testing::TempDir() + "flight_log_not_a_folder";
  std::ofstream(file) << "a file where the folder should be\n";
  try {
    hopnav::FlightLog log(options_in(file), {});
    FAIL() << "a file as the folder was accepted";
  } catch (const hopnav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("flight log: cannot create folder"), std::string::npos) << e.what();
  }
}
