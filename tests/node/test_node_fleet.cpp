// Several vehicles on one domain, and discovery through a Fast DDS discovery
// server instead of multicast.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

#include "hopnav/config/json_reader.hpp"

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

const int kFleetDomain = hopnav::test::test_domain();
const int kServerDomain = hopnav::test::test_domain();
constexpr int kFramesPerVehicle = 20;
// Two nodes make their first fixes (whole-map searches) at once while other
// tests run: at a frame per 200 ms the bounded queue (4 frames) never has to
// drop one, and every status is expected.
constexpr double kRate = 10;

std::string log_of(const std::string& name) { return testing::TempDir() + "node_fleet_" + name + ".log"; }

// Two nodes (uav0, uav1) on one domain, each fed its own replay: each hears
// only its own vehicle's input, and uav0 (configured with fleet ["uav1"])
// also follows uav1's geo-poses.
TEST(NodeFleet, TwoVehiclesOnOneDomainDoNotInterfere) {
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  const std::string domain = std::to_string(kFleetDomain);
  const std::string fleet_config =
      hopnav::test::write_node_config("fleet_uav0", [](nlohmann::json& j) { j["node"]["fleet"] = {"uav1"}; });
  hopnav::dds::Participant participant(hopnav::test::node_config(kFleetDomain).node.participant("hopnav_test_fleet"));
  hopnav::test::OutputRecorder uav0(participant, hopnav::test::node_config(kFleetDomain, "uav0").node);
  hopnav::test::OutputRecorder uav1(participant, hopnav::test::node_config(kFleetDomain, "uav1").node);
  ChildProcess node0(hopnav::test::node_command({"--no-http", "--config", fleet_config, "--domain", domain, "--ns", "uav0", "--quiet"}),
                     log_of("node0"));
  ChildProcess node1(hopnav::test::node_command({"--no-http", "--domain", domain, "--ns", "uav1", "--quiet"}), log_of("node1"));
  ASSERT_TRUE(uav0.wait_matched(scaled(30s)) && uav1.wait_matched(scaled(30s)));

  const std::string frames = std::to_string(kFramesPerVehicle);
  // uav1 flies only half as many frames: a mix-up would show in the counts.
  ChildProcess replay0({program("hopnav-replay"), d.folder, "--ns", "uav0", "--domain", domain, "--rate", scaled_rate(kRate),
                        "--frames", frames, "--linger", "0.2"},
                       log_of("replay0"));
  ChildProcess replay1({program("hopnav-replay"), d.folder, "--ns", "uav1", "--domain", domain, "--rate", scaled_rate(kRate),
                        "--frames", std::to_string(kFramesPerVehicle / 2), "--linger", "0.2"},
                       log_of("replay1"));
  ASSERT_EQ(replay0.wait(scaled(60s)), 0);
  ASSERT_EQ(replay1.wait(scaled(60s)), 0);
  auto dropped = [](hopnav::test::OutputRecorder& r) {
    auto lock = r.lock();
    return r.statuses.empty() ? std::string("no status")
                              : "dropped by the queue: " + std::to_string(r.statuses.back().frames_dropped_queue()) +
                                    ", received: " + std::to_string(r.statuses.back().frames_received());
  };
  ASSERT_TRUE(uav0.wait_statuses(kFramesPerVehicle, scaled(30s))) << dropped(uav0);
  ASSERT_TRUE(uav1.wait_statuses(kFramesPerVehicle / 2, scaled(30s))) << dropped(uav1);
  node0.signal(SIGTERM);
  node1.signal(SIGTERM);
  EXPECT_EQ(node0.wait(scaled(20s)), 0);
  EXPECT_EQ(node1.wait(scaled(20s)), 0);

  auto l0 = uav0.lock();
  auto l1 = uav1.lock();
  EXPECT_EQ(uav0.statuses.size(), static_cast<size_t>(kFramesPerVehicle));
  EXPECT_EQ(uav1.statuses.size(), static_cast<size_t>(kFramesPerVehicle / 2));
  EXPECT_EQ(uav0.statuses.back().frames_received(), static_cast<std::uint64_t>(kFramesPerVehicle));
  EXPECT_EQ(uav1.statuses.back().frames_received(), static_cast<std::uint64_t>(kFramesPerVehicle / 2));
  // Same flight, same positions, whoever flies it.
  ASSERT_GE(uav0.geoposes.size(), uav1.geoposes.size());
  for (size_t k = 0; k < uav1.geoposes.size(); ++k) {
    EXPECT_EQ(uav0.geoposes[k].pose().pose().position().latitude(), uav1.geoposes[k].pose().pose().position().latitude());
  }
  // uav0 followed uav1's poses (its log says how many it heard at the end).
  std::ifstream log(log_of("node0"));
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("vehicle uav1: " + std::to_string(uav1.geoposes.size()) + " poses"), std::string::npos) << text;
}

// With ROS_DISCOVERY_SERVER set, participants find each other only through
// the server: nothing matches while it is down, everything once it runs.
TEST(NodeDiscoveryServer, NodeAndReplayMeetThroughTheServer) {
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  const std::string port = std::to_string(11811 + 100 + ::getpid() % 1000);
  ASSERT_EQ(::setenv("ROS_DISCOVERY_SERVER", ("127.0.0.1:" + port).c_str(), 1), 0);
  const std::string domain = std::to_string(kServerDomain);
  hopnav::dds::Participant participant(hopnav::test::node_config(kServerDomain).node.participant("hopnav_test_ds"));
  hopnav::test::OutputRecorder heard(participant, hopnav::test::node_config(kServerDomain).node);
  ChildProcess node(hopnav::test::node_command({"--no-http", "--domain", domain, "--quiet"}), log_of("ds_node"));
  EXPECT_FALSE(heard.wait_matched(scaled(3s))) << "matched without the discovery server: multicast is still on";
  ChildProcess server({"/usr/bin/fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", port}, log_of("server"));
  ASSERT_TRUE(heard.wait_matched(scaled(30s))) << "no match through the discovery server";
  ChildProcess replay({program("hopnav-replay"), d.folder, "--domain", domain, "--rate", scaled_rate(kRate), "--frames",
                       std::to_string(kFramesPerVehicle), "--linger", "0.2"},
                      log_of("ds_replay"));
  ASSERT_EQ(replay.wait(scaled(60s)), 0);
  EXPECT_TRUE(heard.wait_statuses(kFramesPerVehicle, scaled(30s)));
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);
  ::unsetenv("ROS_DISCOVERY_SERVER");
}

}  // namespace
