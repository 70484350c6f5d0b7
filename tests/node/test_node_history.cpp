// The node's outputs are transient local with a bounded history: a tool that
// matches after the flight started (an operator's echo, a restarted ground
// station) still gets the recent track, and no more than the bound.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "dds/qos.hpp"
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
constexpr size_t kFrames = 30;

size_t lines_starting(const std::string& text, const std::string& prefix) {
  size_t n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += line.rfind(prefix, 0) == 0;
  return n;
}

TEST(NodeHistory, AnEchoStartedAfterTheFlightGetsEveryRecentPose) {
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  const std::string domain = std::to_string(kDomain);
  const hopnav::NodeConfig config = hopnav::test::node_config(kDomain);
  hopnav::dds::Participant participant(config.node.participant("hopnav_test"));
  hopnav::test::OutputRecorder heard(participant, config.node);
  ChildProcess node(hopnav::test::node_command({"--no-http", "--domain", domain, "--quiet"}),
                    testing::TempDir() + "node_history_node.log");
  ASSERT_TRUE(heard.wait_matched(scaled(30s))) << "the node's writers never matched";
  ChildProcess replay({program("hopnav-replay"), d.folder, "--rate", scaled_rate(20), "--domain", domain, "--linger",
                       "0.2", "--frames", std::to_string(kFrames)},
                      testing::TempDir() + "node_history_replay.log");
  ASSERT_EQ(replay.wait(scaled(120s)), 0) << "replay failed";
  ASSERT_TRUE(heard.wait_statuses(kFrames, scaled(30s))) << "statuses: " << heard.statuses.size();
  size_t poses = 0;
  {
    auto lock = heard.lock();
    poses = heard.geoposes.size();
  }
  ASSERT_GT(poses, kFrames / 2);
  ASSERT_LE(poses, static_cast<size_t>(hopnav::dds::kOutputHistoryDepth));

  // The flight is over; an echo that starts now hears it from the history.
  const std::string echo_log = testing::TempDir() + "node_history_echo.log";
  // It stops after 3 s without a sample: the history arrives at once.
  ChildProcess echo({program("hopnav-echo"), "--domain", domain, "--timeout", hopnav::test::scaled_seconds(3)},
                    echo_log);
  EXPECT_EQ(echo.wait(scaled(60s)), 0);
  const std::string out = hopnav::test::text_of(echo_log);
  EXPECT_EQ(lines_starting(out, "hopnav-echo: matched rt/uav0/hop/geopose and rt/uav0/hop/status"), 1u) << out;
  EXPECT_EQ(lines_starting(out, "pose "), poses) << out;
  EXPECT_EQ(lines_starting(out, "status "), kFrames) << out;
  // The first pose heard late is the flight's first.
  auto lock = heard.lock();
  const double first_s = static_cast<double>(hopnav::messages::to_nanoseconds(heard.geoposes.front().header().stamp())) * 1e-9;
  char expected[64];
  std::snprintf(expected, sizeof expected, "pose   t=%.3f ", first_s);
  EXPECT_NE(out.find(expected), std::string::npos) << "expected " << expected << " in\n" << out;
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);
}

}  // namespace
