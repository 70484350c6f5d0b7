// Faults injected into a running flight, and the node's reaction: killed
// with SIGKILL or stopped with SIGTERM mid-flight (the flight log holds every
// fix published), a missing or corrupt map (a clear error, a non-zero exit),
// 30 s without images (lost, not ready, then found again by global search),
// and attitude or altitude gone while images continue (frames rejected with
// the reason, no fix published).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "hopnav/telemetry/flight_log.hpp"
#include "node_test_support.hpp"
#include "support/child_process.hpp"
#include "support/dds_domain.hpp"
#include "support/demo_dataset.hpp"
#include "support/test_data.hpp"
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
namespace fs = std::filesystem;

// Unique among the node tests.
// One test case a process (CTest): they share the process's domain.
const int kKillDomain = hopnav::test::test_domain(), kTermDomain = kKillDomain, kGapDomain = kKillDomain,
          kSensorDomain = kKillDomain, kMapDomain = kKillDomain;

std::string log_of(const std::string& name) { return testing::TempDir() + "faults_" + name + ".log"; }

using hopnav::test::text_of;

// The one flight log the test's node wrote.
hopnav::FlightLogContents the_flight_log() {
  hopnav::FlightArchive archive(hopnav::test::flight_log_dir(), 0);
  const auto list = archive.list(10);
  EXPECT_EQ(list.size(), 1u) << "flights in " << hopnav::test::flight_log_dir();
  if (list.empty()) return {};
  return *archive.read(list.front().id);
}

// Every geo-pose heard is in the log, at the same place.
void expect_every_pose_logged(hopnav::test::OutputRecorder& heard, const hopnav::FlightLogContents& log) {
  std::map<std::int64_t, const hopnav::TrackPoint*> logged;
  for (const auto& p : log.points) logged[p.t_ns] = &p;
  auto lock = heard.lock();
  for (const auto& g : heard.geoposes) {
    const std::int64_t t = hopnav::messages::to_nanoseconds(g.header().stamp());
    const auto it = logged.find(t);
    ASSERT_NE(it, logged.end()) << "the pose of t=" << t << " was published but is not in the log";
    EXPECT_DOUBLE_EQ(it->second->position.lat, g.pose().pose().position().latitude());
    EXPECT_DOUBLE_EQ(it->second->position.lon, g.pose().pose().position().longitude());
  }
}

size_t geoposes_heard(hopnav::test::OutputRecorder& heard) {
  auto lock = heard.lock();
  return heard.geoposes.size();
}

bool wait_for_poses(hopnav::test::OutputRecorder& heard, size_t count, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (geoposes_heard(heard) < count) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(20ms);  // polling what the subscriber heard
  }
  return true;
}

std::vector<std::string> replay_command(const hopnav::Dataset& d, int domain, std::vector<std::string> extra) {
  std::vector<std::string> c = {program("hopnav-replay"), d.folder, "--domain", std::to_string(domain), "--gps"};
  c.insert(c.end(), extra.begin(), extra.end());
  return c;
}

// Each test starts without flight logs of earlier runs.
class NodeFaults : public testing::Test {
 protected:
  void SetUp() override { fs::remove_all(hopnav::test::flight_log_dir()); }
};

TEST_F(NodeFaults, EveryFixPublishedBeforeASigkillIsInTheFlightLog) {
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  const hopnav::NodeConfig config = hopnav::test::node_config(kKillDomain);
  hopnav::dds::Participant participant(config.node.participant("hopnav_test_kill"));
  hopnav::test::OutputRecorder heard(participant, config.node);
  ChildProcess node(hopnav::test::node_command({"--no-http", "--domain", std::to_string(kKillDomain), "--quiet"}),
                    log_of("kill_node"));
  ASSERT_TRUE(heard.wait_matched(scaled(30s)));
  ChildProcess replay(replay_command(d, kKillDomain, {"--rate", scaled_rate(10)}), log_of("kill_replay"));
  ASSERT_TRUE(wait_for_poses(heard, 20, scaled(60s))) << "poses heard: " << geoposes_heard(heard);
  node.signal(SIGKILL);
  ASSERT_EQ(node.wait(scaled(10s)), 128 + SIGKILL);
  std::this_thread::sleep_for(200ms);  // the last samples in flight reach the subscriber
  const auto log = the_flight_log();
  expect_every_pose_logged(heard, log);
  EXPECT_GE(log.points.size(), geoposes_heard(heard));
  EXPECT_EQ(log.bad_lines, 0u) << "a line cut by the kill";
  std::printf("SIGKILL after %zu poses heard: %zu fixes in the log\n", geoposes_heard(heard), log.points.size());
  replay.signal(SIGINT);
  replay.wait(scaled(20s));
}

TEST_F(NodeFaults, SigtermMidFlightLeavesTheTrajectoryOnDiskAndExitsZero) {
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  const hopnav::NodeConfig config = hopnav::test::node_config(kTermDomain);
  hopnav::dds::Participant participant(config.node.participant("hopnav_test_term"));
  hopnav::test::OutputRecorder heard(participant, config.node);
  ChildProcess node(hopnav::test::node_command({"--no-http", "--domain", std::to_string(kTermDomain), "--quiet"}),
                    log_of("term_node"));
  ASSERT_TRUE(heard.wait_matched(scaled(30s)));
  ChildProcess replay(replay_command(d, kTermDomain, {"--rate", scaled_rate(10)}), log_of("term_replay"));
  ASSERT_TRUE(wait_for_poses(heard, 15, scaled(60s)));
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0) << text_of(log_of("term_node"));
  const auto log = the_flight_log();
  expect_every_pose_logged(heard, log);
  // Stopping cleanly publishes what was queued: the log and the wire agree.
  EXPECT_EQ(log.points.size(), geoposes_heard(heard));
  EXPECT_NE(text_of(log_of("term_node")).find("flight log " + hopnav::test::flight_log_dir()), std::string::npos)
      << "the node's log names the flight log";
  replay.signal(SIGINT);
  replay.wait(scaled(20s));
}

TEST_F(NodeFaults, AMissingOrCorruptMapIsAClearErrorAndANonZeroExit) {
  const std::string missing = testing::TempDir() + "no_such_map.tif";
  fs::remove(missing);
  const std::string corrupt = testing::TempDir() + "corrupt_map.tif";
  {
    std::ofstream out(corrupt, std::ios::binary);
    out << "II*";  // a TIFF's first bytes, then nothing a reader can use
    for (int k = 0; k < 4096; ++k) out.put(static_cast<char>((k * 131) & 0xff));
  }
  for (const std::string& raster : {missing, corrupt}) {
    const std::string name = fs::path(raster).stem().string();
    const std::string config =
        hopnav::test::write_node_config("faults_" + name, [&](json& j) { j["map"]["rasters"] = {raster}; });
    ChildProcess node(hopnav::test::node_command({"--no-http", "--config", config, "--domain",
                                                  std::to_string(kMapDomain), "--quiet"}),
                      log_of(name));
    const auto rc = node.wait(scaled(30s));
    ASSERT_TRUE(rc) << "the node ran on without a map";
    EXPECT_NE(*rc, 0);
    EXPECT_LT(*rc, 128) << "it crashed instead of exiting";
    const std::string out = text_of(log_of(name));
    EXPECT_NE(out.find("hopnav-node: geo: "), std::string::npos) << "one line says what is wrong:\n" << out;
    EXPECT_NE(out.find(raster), std::string::npos) << "the message names the file:\n" << out;
    EXPECT_FALSE(fs::exists(hopnav::test::flight_log_dir())) << "a flight was started without a map";
  }
}

TEST_F(NodeFaults, ThirtySecondsWithoutImagesGoLostThenGlobalSearchFindsTheTrackAgain) {
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  const hopnav::NodeConfig config = hopnav::test::node_config(kGapDomain);
  hopnav::dds::Participant participant(config.node.participant("hopnav_test_gap"));
  hopnav::test::OutputRecorder heard(participant, config.node);
  const std::string node_log = log_of("gap_node");
  ChildProcess node(hopnav::test::node_command({"--domain", std::to_string(kGapDomain), "--http-port", "0", "--quiet"}),
                    node_log);
  const int port = hopnav::test::port_from_log(node_log, scaled(30s));
  ASSERT_GT(port, 0);
  httplib::Client http("127.0.0.1", port);
  http.set_read_timeout(10, 0);
  auto get = [&](const char* path, int* status) {
    const auto r = http.Get(path);
    *status = r ? r->status : -1;
    return r ? json::parse(r->body) : json();
  };
  ASSERT_TRUE(heard.wait_matched(scaled(30s)));

  // The camera's publisher flies 15 frames, then dies (SIGKILL: no goodbye).
  {
    ChildProcess replay(replay_command(d, kGapDomain, {"--rate", scaled_rate(10)}), log_of("gap_replay1"));
    ASSERT_TRUE(wait_for_poses(heard, 14, scaled(60s)));
    replay.signal(SIGKILL);
    replay.wait(scaled(10s));
  }
  const auto died = std::chrono::steady_clock::now();
  int status = 0;
  EXPECT_EQ(get("/api/v1/status", &status).at("state"), "registered");
  // 30 s without images: lost (after the localiser's 5 s gap) and not ready.
  bool went_lost = false;
  json ready;
  while (std::chrono::steady_clock::now() - died < 30s) {
    std::this_thread::sleep_for(1s);  // polling the API as an operator's script would
    const json s = get("/api/v1/status", &status);
    ready = get("/readyz", &status);
    if (s.at("state") == "lost") {
      went_lost = true;
      EXPECT_EQ(status, 503);
    }
  }
  EXPECT_TRUE(went_lost) << "the state never went lost";
  EXPECT_EQ(status, 503);
  EXPECT_FALSE(ready.at("checks").at("frames_recent").at("ok").get<bool>()) << ready.dump();

  // The publisher comes back, 40 frames (80 s of flight) further on.
  const size_t resume = 40, frames = 10;
  const size_t before = [&] { auto l = heard.lock(); return heard.statuses.size(); }();
  ChildProcess replay(replay_command(d, kGapDomain, {"--rate", scaled_rate(10), "--start", std::to_string(resume), "--frames",
                                                     std::to_string(frames)}),
                      log_of("gap_replay2"));
  ASSERT_EQ(replay.wait(scaled(60s)), 0) << text_of(log_of("gap_replay2"));
  ASSERT_TRUE(heard.wait_for_stamp(d.frames[resume + frames - 1].t_ns, scaled(30s)));
  auto lock = heard.lock();
  int registered = 0;
  bool global_first = false;
  for (size_t k = before; k < heard.statuses.size(); ++k) {
    const auto& s = heard.statuses[k];
    if (s.state() == "rejected") continue;  // the first frame of a publisher may come before its attitude
    if (!global_first && registered == 0) global_first = s.search_level() == "global";
    if (s.state() == "registered") {
      ++registered;
      EXPECT_LT(s.gps_distance_m(), 100.0) << "a fix far from the truth after the gap";
    }
  }
  lock.unlock();
  EXPECT_TRUE(global_first) << "the first frame after the gap did not search globally";
  EXPECT_GE(registered, static_cast<int>(frames) - 2);
  EXPECT_EQ(get("/readyz", &status).at("ready"), true);
  EXPECT_EQ(status, 200);
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);
}

TEST_F(NodeFaults, WithoutAttitudeOrAltitudeFramesAreRejectedWithTheReasonAndNoFixIsPublished) {
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  const hopnav::NodeConfig config = hopnav::test::node_config(kSensorDomain);
  hopnav::dds::Participant participant(config.node.participant("hopnav_test_sensors"));
  hopnav::test::OutputRecorder heard(participant, config.node);
  ChildProcess node(hopnav::test::node_command({"--no-http", "--domain", std::to_string(kSensorDomain), "--quiet"}),
                    log_of("sensors_node"));
  ASSERT_TRUE(heard.wait_matched(scaled(30s)));
  // Four legs of 8 frames: all inputs; no IMU; no altitude; all again.
  struct Leg {
    const char* topics;
    const char* expected_reason;
  };
  const std::vector<Leg> legs = {{"image,imu,altitude", ""},
                                 {"image,altitude", "no_attitude_at_frame_time"},
                                 {"image,imu", "no_altitude_at_frame_time"},
                                 {"image,imu,altitude", ""}};
  constexpr size_t kLeg = 8;
  for (size_t leg = 0; leg < legs.size(); ++leg) {
    ChildProcess replay(replay_command(d, kSensorDomain, {"--rate", scaled_rate(10), "--start", std::to_string(leg * kLeg),
                                                          "--frames", std::to_string(kLeg), "--topics",
                                                          legs[leg].topics}),
                        log_of("sensors_replay" + std::to_string(leg)));
    ASSERT_EQ(replay.wait(scaled(60s)), 0) << text_of(log_of("sensors_replay" + std::to_string(leg)));
    ASSERT_TRUE(heard.wait_for_stamp(d.frames[(leg + 1) * kLeg - 1].t_ns, scaled(30s))) << "leg " << leg;
  }
  auto lock = heard.lock();
  std::map<std::int64_t, size_t> leg_of;
  for (size_t k = 0; k < legs.size() * kLeg; ++k) leg_of[d.frames[k].t_ns] = k / kLeg;
  std::map<size_t, int> registered, rejected_for_the_reason;
  for (const auto& s : heard.statuses) {
    const size_t leg = leg_of.at(hopnav::messages::to_nanoseconds(s.header().stamp()));
    if (s.state() == "registered") ++registered[leg];
    if (*legs[leg].expected_reason && s.state() == "rejected" && s.reason() == legs[leg].expected_reason) {
      ++rejected_for_the_reason[leg];
    }
  }
  for (const auto& g : heard.geoposes) {
    const size_t leg = leg_of.at(hopnav::messages::to_nanoseconds(g.header().stamp()));
    EXPECT_TRUE(leg == 0 || leg == 3) << "a fix was published without attitude or altitude (leg " << leg << ")";
  }
  // The first frame asks for the first fix's global search; the next applies it.
  EXPECT_GE(registered[0], static_cast<int>(kLeg) - 2);
  EXPECT_EQ(rejected_for_the_reason[1], static_cast<int>(kLeg));
  EXPECT_EQ(rejected_for_the_reason[2], static_cast<int>(kLeg));
  EXPECT_GE(registered[3], static_cast<int>(kLeg) - 2) << "tracking did not come back with the sensors";
  lock.unlock();
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);
}

}  // namespace
