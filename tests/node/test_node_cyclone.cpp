// Wire interoperability with a second DDS vendor: a Cyclone DDS peer (types
// from Cyclone's idlc on the same idl/) publishes the demo flight's images,
// IMU and altitude, the node localises them, and a Cyclone listener receives
// the node's geo-poses and fixes with the values hop-eval computes. The same
// peer plays PX4's uXRCE-DDS side and receives what EKF2 would fuse.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "hopnav/eval/evaluator.hpp"
#include "messages/px4_messages.hpp"
#include "node_test_support.hpp"
#include "support/child_process.hpp"
#include "support/dds_domain.hpp"
#include "support/demo_dataset.hpp"
#include "support/time_scale.hpp"

namespace {

using namespace std::chrono_literals;
using hopnav::test::ChildProcess;
using hopnav::test::program;
using hopnav::test::scaled;
using hopnav::test::scaled_rate;

const int kDomain = hopnav::test::test_domain();
constexpr int kFrames = 20;
constexpr double kMetresPerDegree = 111320.0;

bool file_has_line(const std::string& file, const std::string& line) {
  std::ifstream in(file);
  for (std::string l; std::getline(in, l);) {
    if (l == line) return true;
  }
  return false;
}

TEST(NodeInterop, CycloneDdsPeerFeedsTheNodeAndReadsItsOutputs) {
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  hopnav::Dataset part = d;
  part.frames.resize(kFrames);
  const hopnav::Map map = hopnav::dataset_map(d);
  const auto report = hopnav::run_method("hop", part, map, hopnav::HopConfig::from_preset("hopnav"), nullptr);
  std::map<std::int64_t, hopnav::Estimate> expected;
  for (const auto& f : report.frames) {
    if (f.estimate.accepted && f.estimate.has_position) expected[f.estimate.t_ns] = f.estimate;
  }
  ASSERT_GT(expected.size(), 15u);

  const std::string domain = std::to_string(kDomain);
  const std::string heard_file = testing::TempDir() + "cyclone_heard.txt";
  std::remove(heard_file.c_str());
  ChildProcess node(hopnav::test::node_command({"--no-http", "--domain", domain, "--quiet"}), testing::TempDir() + "cyclone_node.log");
  ChildProcess listener({program("hopnav-cyclone-peer"), "listen", domain, "uav0", std::to_string(expected.size()),
                         heard_file, hopnav::test::scaled_seconds(90)},
                        testing::TempDir() + "cyclone_listener.log");
  // The listener writes "matched" once its readers matched the node's writers.
  const auto until = std::chrono::steady_clock::now() + scaled(30s);
  while (!file_has_line(heard_file, "matched") && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(50ms);  // polling a file another process writes
  }
  ASSERT_TRUE(file_has_line(heard_file, "matched")) << "the Cyclone listener never matched the node";
  ChildProcess publisher({program("hopnav-cyclone-peer"), "publish", domain, "uav0", d.folder,
                          std::to_string(kFrames), scaled_rate(20)},
                         testing::TempDir() + "cyclone_publisher.log");
  ASSERT_EQ(publisher.wait(scaled(60s)), 0) << "the Cyclone publisher failed";
  ASSERT_EQ(listener.wait(scaled(60s)), 0) << "the Cyclone listener did not get every pose and fix";
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);

  std::ifstream in(heard_file);
  int poses = 0, fixes = 0;
  for (std::string line; std::getline(in, line);) {
    std::istringstream row(line);
    std::string kind;
    long long t = 0;
    double lat = 0, lon = 0, variance = 0;
    row >> kind;
    if (kind == "matched") continue;
    row >> t >> lat >> lon >> variance;
    ASSERT_TRUE(expected.count(t)) << line;
    const hopnav::Estimate& e = expected.at(t);
    EXPECT_NEAR(lat, e.position.lat, 0.02 / kMetresPerDegree) << line;
    EXPECT_NEAR(lon, e.position.lon, 0.04 / kMetresPerDegree) << line;
    EXPECT_NEAR(variance, e.covariance_en_m2(0, 0), 1e-2 + 1e-5 * e.covariance_en_m2(0, 0)) << line;
    if (kind == "fix") {
      int type = -1, status = -9;
      row >> type >> status;
      EXPECT_EQ(type, sensor_msgs::msg::NavSatFix_Constants::COVARIANCE_TYPE_KNOWN);
      EXPECT_EQ(status, sensor_msgs::msg::NavSatStatus_Constants::STATUS_FIX);
      ++fixes;
    } else {
      ++poses;
    }
  }
  EXPECT_EQ(poses, static_cast<int>(expected.size()));
  EXPECT_EQ(fixes, static_cast<int>(expected.size()));
}

// PX4 over DDS: the peer plays the demo flight as PX4's /fmu/out topics
// (with PX4's QoS) beside the camera's images, with an 8-s camera outage in
// the middle (the track is lost and found again by a global search); the
// node, configured with node.autopilot, sends every fix to
// /fmu/in/aux_global_position in that release's message: one sample per
// registered frame, at hop-eval's place, eph its sigma, the reset counter
// stepping at the re-initialisation.
constexpr int kPx4Frames = 24;
constexpr size_t kOutageFrom = 10, kOutageTo = 14;  // 0.5 Hz: 10 s without frames

void expect_px4_fixes(const std::string& version) {
  hopnav::Dataset part = hopnav::test::demo_dataset();
  hopnav::keep_first_frames(part, kPx4Frames);
  part.frames.erase(part.frames.begin() + kOutageFrom, part.frames.begin() + kOutageTo);
  part.groundtruth.erase(part.groundtruth.begin() + kOutageFrom, part.groundtruth.begin() + kOutageTo);
  const hopnav::Map map = hopnav::dataset_map(part);
  const auto report = hopnav::run_method("hop", part, map, hopnav::HopConfig::from_preset("hopnav"), nullptr);
  std::map<std::uint64_t, hopnav::Estimate> expected;  // by timestamp_sample, us
  for (const auto& f : report.frames) {
    if (hopnav::messages::is_px4_fix(f.estimate)) expected[static_cast<std::uint64_t>(f.estimate.t_ns / 1000)] = f.estimate;
  }
  ASSERT_GT(expected.size(), 15u);
  ASSERT_GT(expected.rbegin()->second.resets, 0) << "the outage did not make a re-initialisation";

  const int source_id = 7;
  const std::string config = hopnav::test::write_node_config("px4_" + version, [&](nlohmann::json& j) {
    j["node"]["autopilot"] = {{"kind", "px4"}, {"version", version}, {"source_id", source_id}};
  });
  const std::string domain = std::to_string(kDomain);
  const std::string heard_file = testing::TempDir() + "px4_heard_" + version + ".txt";
  std::remove(heard_file.c_str());
  ChildProcess node(hopnav::test::node_command({"--no-http", "--config", config, "--domain", domain, "--quiet"}),
                    testing::TempDir() + "px4_node_" + version + ".log");
  ChildProcess px4({program("hopnav-cyclone-peer"), "px4", domain, "uav0", version, part.folder,
                    std::to_string(kPx4Frames), std::to_string(kOutageFrom), std::to_string(kOutageTo), scaled_rate(20),
                    std::to_string(expected.size()), heard_file, hopnav::test::scaled_seconds(90)},
                   testing::TempDir() + "px4_peer_" + version + ".log");
  ASSERT_EQ(px4.wait(scaled(120s)), 0) << "the PX4 peer did not get every fix";
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);

  std::ifstream in(heard_file);
  int heard = 0;
  std::set<int> counters;
  for (std::string line; std::getline(in, line);) {
    std::istringstream row(line);
    std::string kind, id, source;
    unsigned long long t = 0, stamp = 1;
    double lat = 0, lon = 0, eph = 0;
    int counter = -1;
    row >> kind >> t >> lat >> lon >> eph >> counter >> id >> source >> stamp;
    ASSERT_EQ(kind, "aux") << line;
    ASSERT_TRUE(expected.count(t)) << line;
    const hopnav::Estimate& e = expected.at(t);
    EXPECT_NEAR(lat, e.position.lat, 0.02 / kMetresPerDegree) << line;
    EXPECT_NEAR(lon, e.position.lon, 0.04 / kMetresPerDegree) << line;
    EXPECT_NEAR(eph, e.sigma_m(), 1e-3 + 1e-4 * e.sigma_m()) << line;  // float32 on the wire
    EXPECT_EQ(counter, e.resets % 256) << line;
    EXPECT_EQ(stamp, 0u) << "PX4 stamps the sample on arrival: " << line;
    if (version == "1.18") {
      EXPECT_EQ(id, std::to_string(source_id)) << line;
      EXPECT_EQ(source, "2") << "SOURCE_VISION: " << line;
    }
    counters.insert(counter);
    ++heard;
  }
  EXPECT_EQ(heard, static_cast<int>(expected.size()));
  EXPECT_GE(counters.size(), 2u) << "the reset counter never stepped";
}

// 1.15's VehicleGlobalPosition and VehicleLocalPosition have fewer fields
// under the same type names: the peer reads and writes 1.15's layout, so a
// 1.16 sample would put eph where 1.15 has other bytes.
TEST(NodePx4, Px4_1_15ReceivesEveryFixInItsOwnVehicleGlobalPosition) { expect_px4_fixes("1.15"); }
TEST(NodePx4, Px4_1_16ReceivesEveryFixAsVehicleGlobalPosition) { expect_px4_fixes("1.16"); }
TEST(NodePx4, Px4_1_18ReceivesEveryFixAsAuxGlobalPosition) { expect_px4_fixes("1.18"); }

}  // namespace
