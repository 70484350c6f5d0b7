// 1280 x 960 images (1.2 MB mono8, 3.7 MB rgb8) reach the node over shared
// memory and over UDP: the XML profile's segment and socket sizes are in use.
#include <gtest/gtest.h>

#include <fstream>

#include "dds/ros_endpoints.hpp"
#include "hopnav/config/json_reader.hpp"
#include "messages/dataset_messages.hpp"
#include "node_test_support.hpp"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "support/child_process.hpp"
#include "support/dds_domain.hpp"
#include "support/time_scale.hpp"

namespace {

using hopnav::dds::ImageWriter;

using namespace std::chrono_literals;
using hopnav::test::ChildProcess;
using hopnav::test::program;
using hopnav::test::scaled;

class LargeImages : public testing::TestWithParam<const char*> {};

TEST_P(LargeImages, ReachTheNode) {
  const std::string profile = GetParam();
  const int domain = hopnav::test::test_domain();
  const std::string config_file = hopnav::test::write_node_config(
      std::string("large_images_") + profile, [&](nlohmann::json& j) { j["node"]["participant_profile"] = profile; });
  hopnav::NodeConfig config = hopnav::NodeConfig::load(config_file);
  config.node.domain_id = domain;
  hopnav::dds::Participant participant(config.node.participant("hopnav_test_large"));
  hopnav::test::OutputRecorder heard(participant, config.node);
  ImageWriter images(participant, hopnav::dds_topic_name("uav0", config.node.topics.image),
                     hopnav::dds::sensor_data_writer_qos());
  ChildProcess node(hopnav::test::node_command({"--no-http", "--config", config_file, "--domain", std::to_string(domain), "--quiet"}),
                    testing::TempDir() + "large_images_" + profile + ".log");
  ASSERT_TRUE(heard.wait_matched(scaled(30s)));
  ASSERT_TRUE(images.matched().wait_for(1, scaled(30s)));

  // The node's camera is 640 x 480: it answers each large frame with a status
  // rejecting its format, which proves the frame arrived whole.
  cv::Mat grey(960, 1280, CV_8UC1), colour(960, 1280, CV_8UC3);
  cv::randu(grey, 0, 255);
  cv::randu(colour, 0, 255);
  std::int64_t t = 1000000000;
  for (const cv::Mat* image : {&grey, &colour}) {
    bool answered = false;
    // Repeated until heard: best-effort samples sent before the node's reader
    // has matched our writer are lost (a discovery race, not a size limit).
    for (int attempt = 0; attempt < 15 && !answered; ++attempt) {
      t += 1000000;
      images.write(hopnav::messages::to_image_message(t, *image, "camera"));
      answered = heard.wait_for_stamp(t, scaled(2s));
    }
    ASSERT_TRUE(answered) << profile << ": a " << image->cols << " x " << image->rows << " x "
                          << image->channels() << " frame never arrived";
    auto lock = heard.lock();
    EXPECT_EQ(heard.status_at(t)->reason(), "frame_wrong_format");
  }
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);
}

INSTANTIATE_TEST_SUITE_P(Transports, LargeImages,
                         testing::Values("hopnav_participant", "hopnav_participant_udp"),
                         [](const auto& info) { return std::string(info.param == std::string("hopnav_participant") ? "SharedMemory" : "Udp"); });

}  // namespace
