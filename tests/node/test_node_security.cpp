// DDS Security (node.security): a node whose participants carry certificates
// from the vehicle's CA talks to the replay and a subscriber holding the same
// CA's identities, and to nobody else — neither a participant without
// security nor one with a certificate from another CA hears its geo-poses.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "node_test_support.hpp"
#include "support/child_process.hpp"
#include "support/demo_dataset.hpp"

namespace {

using namespace std::chrono_literals;
using hopnav::test::ChildProcess;
using hopnav::test::program;

constexpr int kDomain = 78;
constexpr int kFrames = 10;

std::string temp(const std::string& name) { return testing::TempDir() + "node_security_" + name; }

// A CA, identities and the signed documents from scripts/dds-security.sh.
hopnav::dds::SecurityOptions make_credentials(const std::string& dir, const std::string& identity) {
  std::filesystem::remove_all(dir);
  const std::string command = "bash " + hopnav::test::repo_path("scripts/dds-security.sh") + " " + dir + " " +
                              identity + " > " + dir + ".log 2>&1";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("dds-security.sh failed: see " + dir + ".log");
  hopnav::dds::SecurityOptions s;
  s.enabled = true;
  s.identity_ca = s.permissions_ca = dir + "/ca.pem";
  s.identity_certificate = dir + "/" + identity + ".pem";
  s.private_key = dir + "/" + identity + ".key";
  s.governance = dir + "/governance.p7s";
  s.permissions = dir + "/permissions.p7s";
  return s;
}

hopnav::NodeOptions node_options(const hopnav::dds::SecurityOptions& security) {
  hopnav::NodeOptions n = hopnav::test::node_config(kDomain).node;
  n.security = security;
  return n;
}

TEST(NodeSecurity, OnlyParticipantsWithTheVehiclesCertificatesHearTheNode) {
  const hopnav::dds::SecurityOptions vehicle = make_credentials(temp("vehicle"), "uav0");
  const hopnav::dds::SecurityOptions intruder = make_credentials(temp("intruder"), "uav0");  // same name, other CA
  const std::string config = hopnav::test::write_node_config("node_security", [&](nlohmann::json& j) {
    j["node"]["security"] = vehicle.to_json();
  });
  const std::string domain = std::to_string(kDomain);

  const hopnav::NodeOptions secured = node_options(vehicle);
  hopnav::dds::Participant trusted(secured.participant("hopnav_test_trusted"));
  hopnav::test::OutputRecorder trusted_heard(trusted, secured);
  hopnav::dds::Participant plain(hopnav::test::node_config(kDomain).node.participant("hopnav_test_plain"));
  hopnav::test::OutputRecorder plain_heard(plain, hopnav::test::node_config(kDomain).node);
  hopnav::dds::Participant foreign(node_options(intruder).participant("hopnav_test_foreign"));
  hopnav::test::OutputRecorder foreign_heard(foreign, node_options(intruder));

  ChildProcess node(hopnav::test::node_command({"--no-http", "--config", config, "--domain", domain, "--quiet"}),
                    temp("node.log"));
  ASSERT_TRUE(trusted_heard.wait_matched(30s)) << "the trusted subscriber never matched the secured node";

  // A replay without the certificates finds no subscriber of its images.
  ChildProcess plain_replay({program("hopnav-replay"), hopnav::test::demo_dataset().folder, "--domain", domain,
                             "--frames", "3", "--wait", "3"},
                            temp("plain_replay.log"));
  EXPECT_NE(plain_replay.wait(30s), 0) << "a replay without certificates was matched by the secured node";

  ChildProcess replay({program("hopnav-replay"), hopnav::test::demo_dataset().folder, "--config", config, "--domain",
                       domain, "--rate", "10", "--frames", std::to_string(kFrames), "--linger", "0.2"},
                      temp("replay.log"));
  ASSERT_EQ(replay.wait(60s), 0);
  ASSERT_TRUE(trusted_heard.wait_statuses(kFrames, 30s));
  {
    auto lock = trusted_heard.lock();
    EXPECT_GE(trusted_heard.geoposes.size(), static_cast<size_t>(kFrames - 2)) << "the first frames may lack sensors";
    for (const auto& p : trusted_heard.geoposes) {
      EXPECT_NEAR(p.pose().pose().position().latitude(), 52.80, 0.05);  // over the demo map
    }
  }
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(20s), 0);
  // Everything the node published went only to the trusted participant.
  EXPECT_FALSE(plain_heard.wait_matched(0ms));
  EXPECT_FALSE(foreign_heard.wait_matched(0ms));
  auto plain_lock = plain_heard.lock();
  auto foreign_lock = foreign_heard.lock();
  EXPECT_TRUE(plain_heard.statuses.empty() && plain_heard.geoposes.empty());
  EXPECT_TRUE(foreign_heard.statuses.empty() && foreign_heard.geoposes.empty());
}

TEST(NodeSecurity, AMissingCertificateIsNamedAtStart) {
  hopnav::dds::SecurityOptions s = make_credentials(temp("missing"), "uav0");
  s.private_key = temp("missing") + "/nope.key";
  const std::string config = hopnav::test::write_node_config("node_security_missing", [&](nlohmann::json& j) {
    j["node"]["security"] = s.to_json();
  });
  ChildProcess node(hopnav::test::node_command({"--no-http", "--config", config, "--domain", std::to_string(kDomain)}),
                    temp("missing_node.log"));
  EXPECT_EQ(node.wait(30s), 1);
  std::ifstream in(temp("missing_node.log"));
  const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(log.find("hopnav-node: dds: security: private_key '" + s.private_key + "' does not exist"),
            std::string::npos)
      << log;
}

}  // namespace
