// Wire interoperability with a second DDS vendor: a Cyclone DDS peer (types
// from Cyclone's idlc on the same idl/) publishes the demo flight's images,
// IMU and altitude, the node localises them, and a Cyclone listener receives
// the node's geo-poses and fixes with the values hop-eval computes.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "hopnav/eval/evaluator.hpp"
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

}  // namespace
