// Two processes and the test: hopnav-replay publishes the demo dataset,
// hopnav-node localises it, this test subscribes to the node's outputs and
// compares them with hop-eval's path (run_method) on the same dataset.
#include <gtest/gtest.h>

#include <cmath>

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
constexpr double kDegreesPerMetre = 1.0 / 111320.0;  // of latitude, near enough for millimetres
constexpr double kSameWithinM = 0.02;

TEST(NodeReplay, EveryFrameYieldsAnOutputAndTheSamePositionsAsTheEvaluator) {
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  const std::string domain = std::to_string(kDomain);
  const hopnav::NodeConfig config = hopnav::test::node_config(kDomain);
  hopnav::dds::Participant participant(config.node.participant("hopnav_test"));
  hopnav::test::OutputRecorder heard(participant, config.node);

  // A queue as deep as the flight: this test compares every frame, and under
  // parallel tests on two cores a first global search can lag the replay by
  // more than the default's four frames (the drop itself is tested in
  // test_pipeline). The rest is the default configuration.
  const std::string config_file = hopnav::test::write_node_config("node_replay", [&](nlohmann::json& j) {
    j["pipeline"]["max_queued_images"] = static_cast<int>(d.frames.size());
  });
  ChildProcess node(hopnav::test::node_command({"--no-http", "--config", config_file, "--domain", domain, "--quiet"}),
                    testing::TempDir() + "node_replay_node.log");
  ASSERT_TRUE(heard.wait_matched(scaled(30s))) << "the node's writers never matched";
  // Rate 20: a frame every 100 ms, well above the localiser's cost.
  ChildProcess replay({program("hopnav-replay"), d.folder, "--rate", scaled_rate(20), "--domain", domain, "--linger", "0.2",
                       "--gps"},
                      testing::TempDir() + "node_replay_replay.log");
  ASSERT_EQ(replay.wait(scaled(120s)), 0) << "replay failed";
  ASSERT_TRUE(heard.wait_statuses(d.frames.size(), scaled(30s)))
      << "statuses: " << heard.statuses.size() << ", dropped by the queue: "
      << (heard.statuses.empty() ? 0 : heard.statuses.back().frames_dropped_queue());
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0) << "the node did not stop cleanly on SIGTERM";

  const hopnav::Map map = hopnav::dataset_map(d);
  const auto report = hopnav::run_method("hop", d, map, hopnav::HopConfig::from_preset("hopnav"), nullptr);
  auto lock = heard.lock();
  ASSERT_EQ(heard.statuses.size(), d.frames.size());
  size_t pose = 0, compared = 0;
  double worst_m = 0.0;
  int without_gps = 0;
  for (size_t k = 0; k < d.frames.size(); ++k) {
    const hopnav::Estimate& e = report.frames[k].estimate;
    EXPECT_EQ(hopnav::messages::to_nanoseconds(heard.statuses[k].header().stamp()), d.frames[k].t_ns);
    const std::string state = e.accepted ? hopnav::to_string(e.state) : "rejected";
    EXPECT_EQ(heard.statuses[k].state(), state) << "frame " << k;
    if (!(e.accepted && e.has_position)) continue;
    ASSERT_LT(pose, heard.geoposes.size());
    const auto& g = heard.geoposes[pose];
    const auto& f = heard.fixes[pose];
    ++pose;
    EXPECT_EQ(hopnav::messages::to_nanoseconds(g.header().stamp()), e.t_ns);
    // Same code path, same numbers, up to what the wire changes: altitude
    // travels as float32 (mavros_msgs/Altitude) and the attitude in ROS axes
    // and back. Measured: at most 1 cm (0.001 map px) on the demo flight.
    const double north_m = (g.pose().pose().position().latitude() - e.position.lat) / kDegreesPerMetre;
    const double east_m = (g.pose().pose().position().longitude() - e.position.lon) / kDegreesPerMetre *
                          std::cos(e.position.lat * M_PI / 180.0);
    worst_m = std::max(worst_m, std::hypot(north_m, east_m));
    EXPECT_LT(std::hypot(north_m, east_m), kSameWithinM) << "frame " << k;
    // The altitude's float32 moves the attitude's share of the covariance by a few ppm.
    const auto same_variance = [](double a, double b) { return std::abs(a - b) <= 1e-3 + 1e-5 * std::abs(b); };
    EXPECT_PRED2(same_variance, g.pose().covariance()[0], e.covariance_en_m2(0, 0));
    EXPECT_PRED2(same_variance, g.pose().covariance()[1], e.covariance_en_m2(0, 1));
    EXPECT_PRED2(same_variance, g.pose().covariance()[7], e.covariance_en_m2(1, 1));
    EXPECT_TRUE(std::isnan(g.pose().pose().position().altitude()));
    EXPECT_EQ(f.latitude(), g.pose().pose().position().latitude());
    EXPECT_EQ(f.position_covariance_type(), sensor_msgs::msg::NavSatFix_Constants::COVARIANCE_TYPE_KNOWN);
    EXPECT_PRED2(same_variance, f.position_covariance()[0], e.covariance_en_m2(0, 0));
    EXPECT_PRED2(same_variance, f.position_covariance()[4], e.covariance_en_m2(1, 1));
    // The replay's GPS is the ground truth: the status compares with it.
    const double gps = heard.statuses[k].gps_distance_m();
    if (std::isnan(gps)) {
      ++without_gps;
    } else {
      EXPECT_NEAR(gps, report.frames[k].error_m, 0.5 + 0.01 * report.frames[k].error_m) << "frame " << k;
    }
    ++compared;
  }
  EXPECT_EQ(pose, heard.geoposes.size());
  EXPECT_GT(compared, 100u);
  EXPECT_LE(without_gps, 2) << "the GPS fix of a frame arrives with it";
  std::printf("node: %zu statuses, %zu geo-poses, at most %.4f m from hop-eval's positions\n", heard.statuses.size(),
              pose, worst_m);
}

}  // namespace
