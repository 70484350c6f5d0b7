// DDS Security (node.security): a node whose participants carry certificates
// from the vehicle's CA talks to the replay and a subscriber holding the same
// CA's identities, and to nobody else — neither a participant without
// security nor one with a certificate from another CA hears its geo-poses.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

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
using hopnav::test::scaled_seconds;

const int kDomain = hopnav::test::test_domain();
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

// UDP datagrams on the loopback interface to one DDS domain's ports, read
// from a raw packet socket (needs CAP_NET_RAW: root here and in CI),
// counting RTPS datagrams and those that carry `needle` in the clear. Other
// tests' domains, running in parallel in the clear, are left out by port.
class LoopbackSniffer {
 public:
  LoopbackSniffer(std::string needle, int domain)
      : needle_(std::move(needle)), first_port_(kPortBase + kDomainGain * domain) {
    fd_ = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    sockaddr_ll where{};
    where.sll_family = AF_PACKET;
    where.sll_protocol = htons(ETH_P_ALL);
    where.sll_ifindex = static_cast<int>(::if_nametoindex("lo"));
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&where), sizeof where) != 0) {
      ::close(fd_);
      fd_ = -1;
      return;
    }
    reader_ = std::thread([this] { read(); });
  }
  ~LoopbackSniffer() {
    running_ = false;
    if (reader_.joinable()) reader_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  bool available() const { return fd_ >= 0; }
  int rtps_packets() const { return rtps_; }
  int packets_with_needle() const { return hits_; }

 private:
  void read() {
    std::vector<char> buffer(1 << 17);
    const std::string rtps = "RTPS";
    while (running_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;  // 100 ms: how often the stop flag is seen
      const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
      if (n <= 0) continue;
      const std::string_view data(buffer.data(), static_cast<size_t>(n));
      if (!to_domain(data)) continue;
      rtps_ += data.find(rtps) != std::string_view::npos;
      hits_ += data.find(needle_) != std::string_view::npos;
    }
  }

  // RTPS's well-known ports (DDSI-RTPS 9.6.1.1): 7400 + 250 x domain + an
  // offset below 250 (discovery, metatraffic and user unicast of each participant).
  static constexpr int kPortBase = 7400, kDomainGain = 250;
  static constexpr size_t kEthernetHeader = 14;

  bool to_domain(std::string_view frame) const {
    if (frame.size() < kEthernetHeader + 20) return false;
    const auto byte = [&](size_t i) { return static_cast<unsigned char>(frame[i]); };
    const size_t ip = kEthernetHeader;
    constexpr unsigned char kUdp = 17;
    if ((byte(ip) >> 4) != 4 || byte(ip + 9) != kUdp) return false;
    const size_t udp = ip + 4 * (byte(ip) & 0x0f);
    if (frame.size() < udp + 8) return false;
    const int port = byte(udp + 2) << 8 | byte(udp + 3);
    return port >= first_port_ && port < first_port_ + kDomainGain;
  }

  std::string needle_;
  int first_port_;
  int fd_ = -1;
  std::atomic<bool> running_{true};
  std::atomic<int> rtps_{0}, hits_{0};
  std::thread reader_;
};

// The default node options on the test's domain with `security`, over UDP
// only (what goes through shared memory never reaches the loopback sniffer).
hopnav::NodeOptions node_options(const hopnav::dds::SecurityOptions& security) {
  hopnav::NodeOptions n = hopnav::test::node_config(kDomain).node;
  n.security = security;
  n.participant_profile = "hopnav_participant_udp";
  return n;
}

TEST(NodeSecurity, OnlyParticipantsWithTheVehiclesCertificatesHearTheNode) {
  const hopnav::dds::SecurityOptions vehicle = make_credentials(temp("vehicle"), "uav0");
  const hopnav::dds::SecurityOptions intruder = make_credentials(temp("intruder"), "uav0");  // same name, other CA
  const std::string config = hopnav::test::write_node_config("node_security", [&](nlohmann::json& j) {
    j["node"]["security"] = vehicle.to_json();
    j["node"]["participant_profile"] = "hopnav_participant_udp";
  });
  // Every status the node publishes says "registered" in its payload; in the
  // clear it would be in the datagrams (it is, 10 of ~3,500, without
  // security); encrypted, never.
  LoopbackSniffer wire("registered", kDomain);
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
  ASSERT_TRUE(trusted_heard.wait_matched(scaled(30s))) << "the trusted subscriber never matched the secured node";

  // A replay without the certificates finds no subscriber of its images.
  ChildProcess plain_replay({program("hopnav-replay"), hopnav::test::demo_dataset().folder, "--domain", domain,
                             "--frames", "3", "--wait", "3"},
                            temp("plain_replay.log"));
  EXPECT_NE(plain_replay.wait(scaled(30s)), 0) << "a replay without certificates was matched by the secured node";

  // Its own wait for the node's readers is long: each secured match is a
  // PKI-DH handshake with every participant here, which took over the
  // replay's default 20 s once while the browser test held both cores.
  ChildProcess replay({program("hopnav-replay"), hopnav::test::demo_dataset().folder, "--config", config, "--domain",
                       domain, "--rate", scaled_rate(10), "--frames", std::to_string(kFrames), "--linger", "0.2",
                       "--wait", scaled_seconds(60)},
                      temp("replay.log"));
  ASSERT_EQ(replay.wait(scaled(120s)), 0);
  ASSERT_TRUE(trusted_heard.wait_statuses(kFrames, scaled(30s)));
  {
    auto lock = trusted_heard.lock();
    EXPECT_GE(trusted_heard.geoposes.size(), static_cast<size_t>(kFrames - 2)) << "the first frames may lack sensors";
    for (const auto& p : trusted_heard.geoposes) {
      EXPECT_NEAR(p.pose().pose().position().latitude(), 52.80, 0.05);  // over the demo map
    }
  }
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);
  if (wire.available()) {
    EXPECT_GT(wire.rtps_packets(), 100) << "the sniffer saw no RTPS traffic: it proves nothing";
    EXPECT_EQ(wire.packets_with_needle(), 0) << "a status went over UDP in the clear";
    std::printf("loopback: %d RTPS datagrams, %d with 'registered' in the clear\n", wire.rtps_packets(),
                wire.packets_with_needle());
  } else {
    std::printf("loopback sniffer unavailable (needs CAP_NET_RAW): the wire is not inspected\n");
  }
  {
    auto lock = trusted_heard.lock();
    EXPECT_TRUE(std::any_of(trusted_heard.statuses.begin(), trusted_heard.statuses.end(),
                            [](const auto& s) { return s.state() == "registered"; }))
        << "no status said 'registered': the wire check would prove nothing";
  }
  // Everything the node published went only to the trusted participant.
  EXPECT_FALSE(plain_heard.wait_matched(scaled(0ms)));
  EXPECT_FALSE(foreign_heard.wait_matched(scaled(0ms)));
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
  EXPECT_EQ(node.wait(scaled(30s)), 1);
  std::ifstream in(temp("missing_node.log"));
  const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(log.find("hopnav-node: dds: security: private_key '" + s.private_key + "' does not exist"),
            std::string::npos)
      << log;
}

}  // namespace
