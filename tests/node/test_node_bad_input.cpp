// Bad samples on every input topic are dropped and counted in the node's
// status topic; the node keeps localising and stops cleanly.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstring>
#include <functional>
#include <thread>

#include "dds/px4_endpoints.hpp"
#include "dds/ros_endpoints.hpp"
#include "mavros_msgs/msg/AltitudePubSubTypes.h"
#include "messages/dataset_messages.hpp"
#include "node_test_support.hpp"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "sensor_msgs/msg/ImuPubSubTypes.h"
#include "support/child_process.hpp"
#include "support/dds_domain.hpp"
#include "support/demo_dataset.hpp"
#include "support/time_scale.hpp"

namespace {

using hopnav::dds::ImageWriter;
using hopnav::dds::ImuWriter;
using hopnav::dds::AltitudeWriter;

using namespace std::chrono_literals;
using hopnav::test::ChildProcess;
using hopnav::test::program;
using hopnav::test::scaled;

const int kDomain = hopnav::test::test_domain();

// Sends bytes as they are under another type's name: what a broken or
// hostile peer puts on the wire.
class RawPayloadType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawPayloadType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 1 << 20;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& bytes = *static_cast<std::vector<uint8_t>*>(data);
    if (bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<uint32_t>(bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<uint32_t>(static_cast<std::vector<uint8_t>*>(data)->size()); };
  }
  void* createData() override { return new std::vector<uint8_t>(); }
  void deleteData(void* data) override { delete static_cast<std::vector<uint8_t>*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};


// A broken or hostile peer on `topic`, from a participant of its own:
// payloads Fast CDR cannot parse under the type `type_name` (a bad
// encapsulation, a cut message, a sequence longer than the message).
void send_unparseable(const hopnav::NodeOptions& n, const std::string& topic_name, const std::string& type_name) {
  using namespace eprosima::fastdds::dds;
  hopnav::dds::Participant raw(n.participant("hopnav_test_raw"));
  TypeSupport type(new RawPayloadType(type_name));
  ASSERT_EQ(type.register_type(raw.get()), ReturnCode_t::RETCODE_OK);
  Topic* topic = raw.get()->create_topic(topic_name, type.get_type_name(), TOPIC_QOS_DEFAULT);
  ASSERT_NE(topic, nullptr);
  DataWriter* writer = raw.publisher()->create_datawriter(topic, hopnav::dds::sensor_data_writer_qos());
  ASSERT_NE(writer, nullptr);
  PublicationMatchedStatus matched;
  for (int k = 0; k < 300 && (writer->get_publication_matched_status(matched), matched.current_count) < 1; ++k) {
    std::this_thread::sleep_for(10ms);  // waiting for the node's reader to match
  }
  std::this_thread::sleep_for(500ms);  // the reader's side of discovery (see the probe above)
  std::vector<uint8_t> bad_encapsulation = {0x00, 0x80, 0x80, 0x40, 0x10, 0x00, 0x01, 0x00, 0x00, 0x0c, 0x00, 0x00};
  std::vector<uint8_t> cut = {0x00, 0x01, 0x00, 0x00, 0x0c, 0x00, 0x00, 0x00};
  std::vector<uint8_t> long_sequence = {0x00, 0x01, 0x00, 0x00, 0, 0, 0, 0, 0, 0, 0, 0, 0x06, 0, 0, 0,
                                        'c', 'a', 'm', 0, 0, 0, 0, 0, 0xff, 0xff, 0xff, 0x7f};
  for (auto* bytes : {&bad_encapsulation, &cut, &long_sequence}) ASSERT_TRUE(writer->write(bytes));
  std::this_thread::sleep_for(500ms);  // best effort: the samples' way to the node
  raw.publisher()->delete_datawriter(writer);
  raw.get()->delete_topic(topic);
}

// Our writers see the node's readers before its readers see our writers,
// and best-effort samples sent in between are lost: probe with frame 4 (and
// the sensors around it) until the node answers with a status.
bool probe_until_answered(const hopnav::Dataset& d, ImageWriter& images, hopnav::test::OutputRecorder& heard,
                          const std::function<void(std::int64_t)>& publish_sensors_near) {
  const std::int64_t t_probe = d.frames[4].t_ns;
  const cv::Mat probe_frame = cv::imread(d.frame_path(d.frames[4]), cv::IMREAD_GRAYSCALE);
  for (int attempt = 0; attempt < 15; ++attempt) {
    publish_sensors_near(t_probe);
    images.write(hopnav::messages::to_image_message(t_probe + attempt, probe_frame, "camera"));
    if (heard.wait_statuses(1, scaled(2s))) return true;
  }
  return false;
}

std::map<std::string, std::uint64_t> counts_of(const hopnav_msgs::msg::RegistrationStatus& s) {
  std::map<std::string, std::uint64_t> counts;
  for (size_t i = 0; i < s.rejected_reasons().size(); ++i) counts[s.rejected_reasons()[i]] = s.rejected_counts()[i];
  return counts;
}

TEST(NodeBadInput, MalformedSamplesAreDroppedAndCountedAndTheNodeKeepsWorking) {
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  const hopnav::NodeConfig config = hopnav::test::node_config(kDomain);
  const hopnav::NodeOptions& n = config.node;
  hopnav::dds::Participant participant(n.participant("hopnav_test_bad_input"));
  hopnav::test::OutputRecorder heard(participant, n);
  ImageWriter images(participant, hopnav::dds_topic_name(n.vehicle_namespace, n.topics.image),
                     hopnav::dds::sensor_data_writer_qos());
  ImuWriter imu(participant, hopnav::dds_topic_name(n.vehicle_namespace, n.topics.imu),
                hopnav::dds::sensor_data_writer_qos());
  AltitudeWriter altitude(participant, hopnav::dds_topic_name(n.vehicle_namespace, n.topics.altitude),
                          hopnav::dds::sensor_data_writer_qos());

  ChildProcess node(hopnav::test::node_command({"--no-http", "--domain", std::to_string(kDomain), "--quiet"}),
                    testing::TempDir() + "node_bad_input.log");
  ASSERT_TRUE(heard.wait_matched(scaled(30s)));
  ASSERT_TRUE(images.matched().wait_for(1, scaled(30s)) && imu.matched().wait_for(1, scaled(30s)) &&
              altitude.matched().wait_for(1, scaled(30s)));

  const cv::Mat frame = cv::imread(d.frame_path(d.frames[5]), cv::IMREAD_GRAYSCALE);
  const std::int64_t t = d.frames[5].t_ns;
  const auto good_image = hopnav::messages::to_image_message(t, frame, "camera");
  auto publish_sensors_near = [&](std::int64_t around) {
    for (const auto& s : d.imu) {
      if (std::abs(s.t_ns - around) < 1000000000) {
        imu.write(hopnav::messages::to_imu_message(s, hopnav::messages::ImuFrame::enu_flu));
      }
    }
    for (const auto& s : d.altitude) {
      if (std::abs(s.t_ns - around) < 1000000000) altitude.write(hopnav::messages::to_altitude_message(s));
    }
  };

  ASSERT_TRUE(probe_until_answered(d, images, heard, publish_sensors_near)) << "the node never answered";
  const std::uint64_t frames_before = [&] {
    auto lock = heard.lock();
    return heard.statuses.back().frames_received();
  }();

  // Images: data size != step x height, step shorter than a row, unknown encoding.
  auto short_data = good_image;
  short_data.data().resize(short_data.data().size() - 7);
  images.write(short_data);
  auto short_step = good_image;
  short_step.step(short_step.width() - 1);
  short_step.data().resize(static_cast<size_t>(short_step.step()) * short_step.height());
  images.write(short_step);
  auto unknown = good_image;
  unknown.encoding("yuv422_yuy2_whatever");
  images.write(unknown);
  // IMU: NaN quaternion, non-unit quaternion. Altitude: NaN.
  auto nan_imu = hopnav::messages::to_imu_message(d.imu[0], hopnav::messages::ImuFrame::enu_flu);
  nan_imu.orientation().x(std::numeric_limits<double>::quiet_NaN());
  imu.write(nan_imu);
  auto long_imu = hopnav::messages::to_imu_message(d.imu[0], hopnav::messages::ImuFrame::enu_flu);
  long_imu.orientation().w(3.0);
  imu.write(long_imu);
  auto nan_alt = hopnav::messages::to_altitude_message(d.altitude[0]);
  nan_alt.relative(std::numeric_limits<float>::quiet_NaN());
  altitude.write(nan_alt);

  // Payloads Fast CDR cannot parse, from a second participant that calls
  // raw bytes an Image: a bad encapsulation (made the generated code throw
  // out of the receive thread before dds/guarded_type.hpp), a cut message,
  // a sequence longer than the message.
  send_unparseable(n, hopnav::dds_topic_name(n.vehicle_namespace, n.topics.image),
                   sensor_msgs::msg::ImagePubSubType().getName());

  // Then good sensors around the frame and the frame: it is localised.
  publish_sensors_near(t);
  images.write(good_image);
  ASSERT_TRUE(heard.wait_for_stamp(t, scaled(30s)));
  // A frame older than the last: rejected by the localiser, counted.
  images.write(hopnav::messages::to_image_message(t - 500000000, frame, "camera"));
  ASSERT_TRUE(heard.wait_for_stamp(t - 500000000, scaled(30s)));

  {
    auto lock = heard.lock();
    const auto& good = *heard.status_at(t);
    const auto& old = *heard.status_at(t - 500000000);
    EXPECT_NE(good.state(), "rejected") << good.reason();
    EXPECT_EQ(old.state(), "rejected");
    EXPECT_EQ(old.reason(), "frame_out_of_order");
    const auto counts = counts_of(old);
    for (const char* reason : {"image_data_size_mismatch", "image_step_too_small", "image_unknown_encoding",
                               "imu_invalid_orientation", "altitude_not_finite", "frame_out_of_order"}) {
      EXPECT_EQ(counts.count(reason) ? counts.at(reason) : 0, reason == std::string("imu_invalid_orientation") ? 2u : 1u)
          << reason;
    }
    EXPECT_GE(old.frames_received(), frames_before + 2);  // the two well-formed ones, and nothing lost
    EXPECT_GE(counts.count("image_malformed_cdr") ? counts.at("image_malformed_cdr") : 0, 1u)
        << "the payloads Fast CDR refused are counted";
  }
  EXPECT_FALSE(node.wait(0ms).has_value()) << "the node must still run";
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);
}

// With node.autopilot px4 the same holds for PX4's topics: NaN or
// non-unit attitudes, NaN gyro rates, heights neither valid nor above the
// ground, and payloads Fast CDR cannot parse are dropped and counted; a good
// frame is still localised.
TEST(NodeBadInput, BadPx4SamplesAreDroppedAndCounted) {
  const hopnav::Dataset& d = hopnav::test::demo_dataset();
  const std::string config_file = hopnav::test::write_node_config("px4_bad_input", [](nlohmann::json& j) {
    j["node"]["autopilot"] = {{"kind", "px4"}, {"version", "1.18"}};
  });
  hopnav::NodeConfig config = hopnav::NodeConfig::load(config_file);
  config.node.domain_id = kDomain;
  const hopnav::NodeOptions& n = config.node;
  const hopnav::Px4Topics px4 = hopnav::px4_topics(n.autopilot);
  hopnav::dds::Participant participant(n.participant("hopnav_test_px4_bad_input"));
  hopnav::test::OutputRecorder heard(participant, n);
  ImageWriter images(participant, hopnav::dds_topic_name(n.vehicle_namespace, n.topics.image),
                     hopnav::dds::sensor_data_writer_qos());
  hopnav::dds::Px4AttitudeWriter attitude(participant, px4.attitude, hopnav::dds::px4_writer_qos());
  hopnav::dds::Px4SensorWriter gyro(participant, px4.sensor_combined, hopnav::dds::px4_writer_qos());
  hopnav::dds::Px4LocalPositionWriter height(participant, px4.local_position, hopnav::dds::px4_writer_qos());
  ChildProcess node(hopnav::test::node_command({"--no-http", "--config", config_file, "--domain",
                                                std::to_string(kDomain), "--quiet"}),
                    testing::TempDir() + "node_px4_bad_input.log");
  ASSERT_TRUE(heard.wait_matched(scaled(30s)));
  ASSERT_TRUE(images.matched().wait_for(1, scaled(30s)) && attitude.matched().wait_for(1, scaled(30s)) &&
              gyro.matched().wait_for(1, scaled(30s)) && height.matched().wait_for(1, scaled(30s)));

  auto px4_attitude = [](const hopnav::ImuSample& s) {
    px4_msgs::msg::VehicleAttitude m;
    m.timestamp(static_cast<std::uint64_t>(s.t_ns / 1000));
    m.timestamp_sample(m.timestamp());
    m.q({static_cast<float>(s.attitude.w()), static_cast<float>(s.attitude.x()), static_cast<float>(s.attitude.y()),
         static_cast<float>(s.attitude.z())});
    return m;
  };
  auto px4_height = [](const hopnav::AltitudeSample& s) {
    px4_msgs::msg::VehicleLocalPosition m;
    m.timestamp(static_cast<std::uint64_t>(s.t_ns / 1000));
    m.timestamp_sample(m.timestamp());
    m.z_valid(true);
    m.z(static_cast<float>(-s.altitude_m));
    return m;
  };
  auto publish_sensors_near = [&](std::int64_t around) {
    for (const auto& s : d.imu) {
      if (std::abs(s.t_ns - around) < 1000000000) attitude.write(px4_attitude(s));
    }
    for (const auto& s : d.altitude) {
      if (std::abs(s.t_ns - around) < 1000000000) height.write(px4_height(s));
    }
  };
  ASSERT_TRUE(probe_until_answered(d, images, heard, publish_sensors_near)) << "the node never answered";

  const float nan = std::numeric_limits<float>::quiet_NaN();
  auto nan_q = px4_attitude(d.imu[0]);
  nan_q.q()[1] = nan;
  attitude.write(nan_q);
  auto long_q = px4_attitude(d.imu[0]);
  long_q.q()[0] = 3.0F;
  attitude.write(long_q);
  px4_msgs::msg::SensorCombined nan_gyro;
  nan_gyro.gyro_rad({0.0F, nan, 0.0F});
  gyro.write(nan_gyro);
  auto no_height = px4_height(d.altitude[0]);
  no_height.z_valid(false);
  height.write(no_height);
  auto below = px4_height(d.altitude[0]);
  below.z(5.0F);  // 5 m below the take-off point
  height.write(below);
  send_unparseable(n, px4.attitude, px4_msgs::msg::VehicleAttitudePubSubType().getName());

  // A good frame is localised; an older one is rejected, and its status has the counts.
  const std::int64_t t = d.frames[5].t_ns;
  const cv::Mat frame = cv::imread(d.frame_path(d.frames[5]), cv::IMREAD_GRAYSCALE);
  publish_sensors_near(t);
  images.write(hopnav::messages::to_image_message(t, frame, "camera"));
  ASSERT_TRUE(heard.wait_for_stamp(t, scaled(30s)));
  images.write(hopnav::messages::to_image_message(t - 500000000, frame, "camera"));
  ASSERT_TRUE(heard.wait_for_stamp(t - 500000000, scaled(30s)));
  {
    auto lock = heard.lock();
    EXPECT_NE(heard.status_at(t)->state(), "rejected") << heard.status_at(t)->reason();
    const auto counts = counts_of(*heard.status_at(t - 500000000));
    for (const char* reason : {"px4_gyro_not_finite", "px4_height_invalid", "px4_height_not_above_ground"}) {
      EXPECT_EQ(counts.count(reason) ? counts.at(reason) : 0, 1u) << reason;
    }
    EXPECT_EQ(counts.count("px4_attitude_invalid") ? counts.at("px4_attitude_invalid") : 0, 2u);
    EXPECT_GE(counts.count("px4_attitude_malformed_cdr") ? counts.at("px4_attitude_malformed_cdr") : 0, 1u);
  }
  EXPECT_FALSE(node.wait(0ms).has_value()) << "the node must still run";
  node.signal(SIGTERM);
  EXPECT_EQ(node.wait(scaled(20s)), 0);
}

}  // namespace
