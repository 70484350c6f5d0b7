// The dashboard in a real browser (Debian's Chromium driven by
// playwright-core, web/tests/dashboard_check.mjs) while a replay flies: tiles,
// the live track, the status panel, laptop and tablet layouts, screenshots;
// then the node restarts under the open page, which must reconnect by itself.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include <atomic>

#include "dds/qos.hpp"
#include "hopnav/geo/map_builder.hpp"
#include "node/node_test_support.hpp"
#include "support/child_process.hpp"
#include "support/dds_domain.hpp"
#include "support/demo_dataset.hpp"
#include "support/test_data.hpp"
#include "support/time_scale.hpp"

namespace {

using namespace std::chrono_literals;
using hopnav::test::ChildProcess;
using hopnav::test::program;
using hopnav::test::scaled;
using hopnav::test::scaled_rate;
namespace fs = std::filesystem;

const int kDomain = hopnav::test::test_domain();
constexpr const char* kChromium = "/usr/bin/chromium";

using hopnav::test::text_of;

TEST(DashboardBrowser, ShowsTheLiveFlightAndReconnectsAfterTheNodeRestarts) {
  const std::string web = hopnav::test::repo_path("web");
  for (const std::string& needed : {std::string(HOPNAV_NODEJS), std::string(kChromium), web + "/node_modules/leaflet",
                                    web + "/node_modules/playwright-core"}) {
    ASSERT_TRUE(!needed.empty() && fs::exists(needed)) << "missing '" << needed << "': scripts/setup.sh installs it";
  }
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  fs::remove_all(hopnav::test::flight_log_dir());  // the only earlier flight will be the one before the restart
  const std::string domain = std::to_string(kDomain);
  const std::string dir = testing::TempDir();
  // The node follows another vehicle, uav1, whose geo-poses this test
  // publishes from the middle of the map.
  const std::string config =
      hopnav::test::write_node_config("dashboard", [](nlohmann::json& j) { j["node"]["fleet"] = {"uav1"}; });
  const hopnav::NodeConfig node_config = hopnav::test::node_config(kDomain);
  hopnav::dds::Participant participant(node_config.node.participant("hopnav_test_dashboard"));
  hopnav::dds::GeoPoseWriter uav1(participant, hopnav::dds_topic_name("uav1", node_config.node.topics.geopose),
                                  hopnav::dds::reliable_writer_qos());
  const hopnav::Map map = hopnav::build_map(node_config.hop.map);
  const hopnav::LatLon middle = map.pixel_to_latlon({map.width() / 2.0, map.height() / 2.0});
  std::atomic<bool> flying{true};
  std::thread other_vehicle([&] {
    for (int k = 0; flying; ++k) {
      geographic_msgs::msg::GeoPoseWithCovarianceStamped pose;
      pose.header().stamp().sec(k);
      pose.pose().pose().position().latitude(middle.lat);
      pose.pose().pose().position().longitude(middle.lon);
      pose.pose().pose().orientation().w(1.0);
      uav1.write(pose);
      std::this_thread::sleep_for(500ms);  // a 2 Hz vehicle
    }
  });
  // Stopped and joined however the test ends: a failed ASSERT must not leave it running.
  struct StopOnExit {
    std::atomic<bool>& flying;
    std::thread& t;
    ~StopOnExit() {
      flying = false;
      if (t.joinable()) t.join();
    }
  } stop_other_vehicle{flying, other_vehicle};
  std::optional<ChildProcess> node;
  node.emplace(hopnav::test::node_command({"--config", config, "--domain", domain, "--http-port", "0", "--quiet"}),
               dir + "dashboard_node1.log");
  const int port = hopnav::test::port_from_log(dir + "dashboard_node1.log", scaled(30s));
  ASSERT_GT(port, 0) << "the node never said where it listens";

  // Rate 4: a frame every 0.5 s, a minute of flight: the page is checked
  // while it flies, and the restarted node still gets frames to localise.
  ChildProcess replay({program("hopnav-replay"), d.folder, "--rate", scaled_rate(4), "--domain", domain, "--gps"},
                      dir + "dashboard_replay.log");
  const std::string restart_signal = dir + "dashboard_restart.signal";
  fs::remove(restart_signal);
  fs::create_directories(HOPNAV_ARTIFACT_DIR);
  const std::string check_log = dir + "dashboard_check.log";
  ChildProcess check({HOPNAV_NODEJS, web + "/tests/dashboard_check.mjs", "--url",
                      "http://127.0.0.1:" + std::to_string(port) + "/", "--screenshot",
                      std::string(HOPNAV_ARTIFACT_DIR) + "/dashboard.png", "--min-fixes", "10", "--restart-signal",
                      restart_signal, "--timeout-s", hopnav::test::scaled_seconds(90)},
                     check_log);

  // The browser says when it has seen the flight; then the node restarts.
  const auto until = std::chrono::steady_clock::now() + scaled(150s);
  while (!fs::exists(restart_signal) && !check.wait(0ms) && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(100ms);  // polling a file the browser check writes
  }
  ASSERT_TRUE(fs::exists(restart_signal)) << "the first checks failed:\n" << text_of(check_log);
  node->signal(SIGTERM);
  ASSERT_EQ(node->wait(20s), 0) << "the node did not stop on SIGTERM";
  node.reset();
  node.emplace(hopnav::test::node_command({"--config", config, "--domain", domain, "--http-port",
                                        std::to_string(port), "--quiet"}),
               dir + "dashboard_node2.log");

  const auto rc = check.wait(scaled(180s));
  const std::string out = text_of(check_log);
  std::printf("%s", out.c_str());
  EXPECT_EQ(rc, 0) << out << "\nnode after the restart:\n" << text_of(dir + "dashboard_node2.log");
  EXPECT_NE(out.find("reconnected by itself"), std::string::npos);
  EXPECT_TRUE(fs::exists(std::string(HOPNAV_ARTIFACT_DIR) + "/dashboard.png"));
  EXPECT_TRUE(fs::exists(std::string(HOPNAV_ARTIFACT_DIR) + "/dashboard-tablet.png"));
  EXPECT_NE(out.find("other vehicle uav1 on the map"), std::string::npos);
  replay.signal(SIGINT);
  replay.wait(scaled(20s));
  node->signal(SIGTERM);
  EXPECT_EQ(node->wait(20s), 0);
}

}  // namespace
