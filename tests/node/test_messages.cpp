// Conversions between ROS 2 messages and the localiser's inputs/outputs, and
// the node's configuration: no DDS traffic, just the functions.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "hopnav/core/error.hpp"
#include "messages/dataset_messages.hpp"
#include "messages/input_messages.hpp"
#include "messages/output_messages.hpp"
#include "messages/ros_frames.hpp"
#include "messages/stamp.hpp"
#include "node_config.hpp"
#include "sensor_msgs/msg/NavSatStatus.h"
#include "support/test_data.hpp"

namespace {

using namespace hopnav::messages;

sensor_msgs::msg::Image image_message(const std::string& encoding, int width, int height, int step,
                                      const std::vector<std::uint8_t>& data, bool big_endian = false) {
  sensor_msgs::msg::Image m;
  m.encoding(encoding);
  m.width(width);
  m.height(height);
  m.step(step);
  m.is_bigendian(big_endian ? 1 : 0);
  m.data(data);
  m.header().stamp(to_stamp(1500000000));
  return m;
}

TEST(ImageMessages, EveryEncodingBecomesTheSameGrey) {
  // One pixel of (R, G, B) = (200, 100, 50): grey 0.299 R + 0.587 G + 0.114 B = 124.
  const std::uint8_t r = 200, g = 100, b = 50;
  const auto rgb = decode_image(image_message("rgb8", 1, 1, 3, {r, g, b}));
  const auto bgr = decode_image(image_message("bgr8", 1, 1, 3, {b, g, r}));
  const auto rgba = decode_image(image_message("rgba8", 1, 1, 4, {r, g, b, 255}));
  const auto bgra = decode_image(image_message("bgra8", 1, 1, 4, {b, g, r, 255}));
  for (const auto* d : {&rgb, &bgr, &rgba, &bgra}) {
    ASSERT_TRUE(d->value.has_value()) << d->reason;
    EXPECT_EQ(d->value->grey.at<std::uint8_t>(0, 0), 124);
    EXPECT_EQ(d->value->t_ns, 1500000000);
  }
  const auto mono = decode_image(image_message("mono8", 2, 1, 2, {7, 9}));
  EXPECT_EQ(mono.value->grey.at<std::uint8_t>(0, 1), 9);
  // mono16: the top 8 bits, in either byte order.
  const auto little = decode_image(image_message("mono16", 1, 1, 2, {0x34, 0xAB}));
  const auto big = decode_image(image_message("mono16", 1, 1, 2, {0xAB, 0x34}, true));
  EXPECT_EQ(little.value->grey.at<std::uint8_t>(0, 0), 0xAB);
  EXPECT_EQ(big.value->grey.at<std::uint8_t>(0, 0), 0xAB);
}

TEST(ImageMessages, PaddedRowsAreRead) {
  // Two rows of 3 px with a step of 4: the padding byte is not image.
  const auto d = decode_image(image_message("mono8", 3, 2, 4, {1, 2, 3, 99, 4, 5, 6, 99}));
  ASSERT_TRUE(d.value.has_value());
  EXPECT_EQ(d.value->grey.at<std::uint8_t>(1, 2), 6);
  EXPECT_EQ(cv::sum(d.value->grey)[0], 21.0);
}

TEST(ImageMessages, MalformedImagesAreDroppedWithTheReason) {
  EXPECT_EQ(decode_image(image_message("yuv422", 2, 2, 4, std::vector<std::uint8_t>(8))).reason,
            "image_unknown_encoding");
  EXPECT_EQ(decode_image(image_message("mono8", 0, 2, 0, {})).reason, "image_empty");
  EXPECT_EQ(decode_image(image_message("rgb8", 4, 2, 11, std::vector<std::uint8_t>(22))).reason, "image_step_too_small");
  EXPECT_EQ(decode_image(image_message("mono8", 4, 2, 4, std::vector<std::uint8_t>(7))).reason,
            "image_data_size_mismatch");
  // Huge claimed sizes with little data: rejected by arithmetic, nothing allocated.
  EXPECT_EQ(decode_image(image_message("rgba8", 4000000000u, 4000000000u, 4000000000u, {1})).reason,
            "image_step_too_small");
}

TEST(RosFrames, LevelNorthFacingIsIdentityInNedAndYaw90InEnu) {
  const Eigen::Quaterniond q = enu_flu_from_ned_frd(Eigen::Quaterniond::Identity());
  // Nose (FLU x) points north = ENU y; left (FLU y) points west = -ENU x; up is up.
  EXPECT_TRUE((q * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE((q * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE((q * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  // Any attitude survives the round trip.
  const Eigen::Quaterniond a = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, -2, 0.5).normalized()));
  EXPECT_TRUE(ned_frd_from_enu_flu(enu_flu_from_ned_frd(a)).isApprox(a, 1e-12));
}

TEST(ImuMessages, AttitudeAndRatesComeInRosAxes) {
  hopnav::ImuSample s;
  s.t_ns = 42;
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));  // yaw 0.5 rad east of north
  s.body_rates = {0.1, 0.2, 0.3};
  const auto msg = to_imu_message(s, ImuFrame::enu_flu);
  const auto back = decode_imu(msg, ImuFrame::enu_flu);
  ASSERT_TRUE(back.value.has_value());
  EXPECT_TRUE(back.value->attitude.isApprox(s.attitude, 1e-12));
  EXPECT_TRUE(back.value->body_rates.isApprox(s.body_rates, 1e-12));
  EXPECT_DOUBLE_EQ(msg.angular_velocity().y(), -0.2);  // FLU: left, not right
  EXPECT_EQ(back.value->t_ns, 42);
}

TEST(ImuMessages, InvalidSamplesAreDroppedWithTheReason) {
  hopnav::ImuSample s;
  s.attitude = Eigen::Quaterniond::Identity();
  s.body_rates = Eigen::Vector3d::Zero();
  auto m = to_imu_message(s, ImuFrame::enu_flu);
  auto nan = m;
  nan.orientation().z(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(decode_imu(nan, ImuFrame::enu_flu).reason, "imu_invalid_orientation");
  auto zero = m;
  zero.orientation({});
  EXPECT_EQ(decode_imu(zero, ImuFrame::enu_flu).reason, "imu_invalid_orientation");
  auto unknown = m;
  unknown.orientation_covariance()[0] = -1.0;
  EXPECT_EQ(decode_imu(unknown, ImuFrame::enu_flu).reason, "imu_no_orientation");
  auto rates = m;
  rates.angular_velocity().x(std::numeric_limits<double>::infinity());
  EXPECT_EQ(decode_imu(rates, ImuFrame::enu_flu).reason, "imu_invalid_rates");
  EXPECT_THROW(imu_frame_from_string("nwu"), hopnav::Error);
}

TEST(AltitudeMessages, TheConfiguredFieldIsTheHeight) {
  mavros_msgs::msg::Altitude m;
  m.relative(81.5f);
  m.bottom_clearance(79.0f);
  m.amsl(std::numeric_limits<float>::quiet_NaN());
  EXPECT_DOUBLE_EQ(decode_altitude(m, "relative").value->altitude_m, 81.5);
  EXPECT_DOUBLE_EQ(decode_altitude(m, "bottom_clearance").value->altitude_m, 79.0);
  EXPECT_EQ(decode_altitude(m, "amsl").reason, "altitude_not_finite");
  EXPECT_THROW(decode_altitude(m, "height"), hopnav::Error);
}

TEST(Stamps, NanosecondsRoundTripIncludingNegative) {
  for (std::int64_t t : {0LL, 1LL, 999999999LL, 1000000000LL, 1702468800123456789LL, -1LL, -1500000000LL}) {
    const auto s = to_stamp(t);
    EXPECT_LT(s.nanosec(), 1000000000u);
    EXPECT_EQ(to_nanoseconds(s), t);
  }
}

TEST(OutputMessages, PoseFixAndStatusCarryTheEstimate) {
  hopnav::PipelineOutput out;
  out.estimate.t_ns = 7000000001;
  out.estimate.accepted = true;
  out.estimate.has_position = true;
  out.estimate.state = hopnav::TrackState::predicted;
  out.estimate.position = {52.5, 13.25};
  out.estimate.covariance_en_m2 = cv::Matx22d(9.0, 1.5, 1.5, 4.0);  // m^2, (east, north)
  out.estimate.md = 0.4;
  out.rejected = {{"no_attitude_at_frame_time", 2}};
  const auto pose = to_geopose(out);
  EXPECT_EQ(to_nanoseconds(pose.header().stamp()), 7000000001);
  EXPECT_DOUBLE_EQ(pose.pose().pose().position().latitude(), 52.5);
  EXPECT_DOUBLE_EQ(pose.pose().covariance()[0], 9.0);
  EXPECT_DOUBLE_EQ(pose.pose().covariance()[1], 1.5);
  EXPECT_DOUBLE_EQ(pose.pose().covariance()[6], 1.5);
  EXPECT_DOUBLE_EQ(pose.pose().covariance()[7], 4.0);
  EXPECT_DOUBLE_EQ(pose.pose().covariance()[14], kUnknownVariance);
  EXPECT_TRUE(std::isnan(pose.pose().pose().position().altitude()));
  const auto fix = to_navsatfix(out);
  EXPECT_EQ(fix.status().status(), sensor_msgs::msg::NavSatStatus_Constants::STATUS_FIX);
  EXPECT_DOUBLE_EQ(fix.position_covariance()[0], 9.0);
  EXPECT_DOUBLE_EQ(fix.position_covariance()[1], 1.5);
  EXPECT_DOUBLE_EQ(fix.position_covariance()[4], 4.0);
  EXPECT_EQ(fix.position_covariance_type(), sensor_msgs::msg::NavSatFix_Constants::COVARIANCE_TYPE_KNOWN);
  out.estimate.state = hopnav::TrackState::lost;
  EXPECT_EQ(to_navsatfix(out).status().status(), sensor_msgs::msg::NavSatStatus_Constants::STATUS_NO_FIX);
  const auto status = to_status(out, {{"image_empty", 5}});
  EXPECT_EQ(status.state(), "lost");
  EXPECT_DOUBLE_EQ(status.md(), 0.4);
  ASSERT_EQ(status.rejected_reasons().size(), 2u);
  EXPECT_EQ(status.rejected_reasons()[1], "image_empty");
  EXPECT_EQ(status.rejected_counts()[1], 5u);
  out.estimate.accepted = false;
  out.estimate.reason = hopnav::Reason::frame_out_of_order;
  EXPECT_FALSE(has_new_position(out));
  EXPECT_EQ(to_status(out, {}).state(), "rejected");
}

std::string write_config(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(NodeConfig, LoadsEchoesAndRejectsBadValuesByName) {
  const hopnav::NodeConfig def = hopnav::NodeConfig::load(hopnav::test::repo_path("config/default.json"));
  EXPECT_EQ(def.node.vehicle_namespace, "uav0");
  EXPECT_EQ(def.hop.camera.width, 640);
  EXPECT_EQ(hopnav::dds_topic_name("uav0", def.node.topics.image), "rt/uav0/camera/image_raw");
  EXPECT_EQ(hopnav::dds_topic_name("", "hop/fix"), "rt/hop/fix");
  EXPECT_EQ(def.to_json()["node"]["namespace"], "uav0");
  auto error_of = [](const std::string& file) {
    try {
      hopnav::NodeConfig::load(file);
    } catch (const hopnav::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of(write_config("bad_ns.json", R"({"node": {"namespace": "uav 0"}})")).find("node.namespace"),
            std::string::npos);
  EXPECT_NE(error_of(write_config("bad_key.json", R"({"node": {"domain": 3}})")).find("node.domain"), std::string::npos);
  EXPECT_NE(error_of(write_config("bad_domain.json", R"({"node": {"domain_id": 400}})")).find("node.domain_id"),
            std::string::npos);
  EXPECT_NE(error_of(write_config("bad_field.json", R"({"node": {"altitude_field": "agl"}})")).find("altitude_field"),
            std::string::npos);
  EXPECT_NE(error_of(write_config("bad_camera.json", R"({"camera": {"fx": -1}})")).find("camera.fx"), std::string::npos);
  EXPECT_NE(error_of(write_config("bad_topic.json", R"({"node": {"topics": {"image": "/x//y"}}})")).find("node.topics.image"),
            std::string::npos);
  // Security on needs every file; off, the paths may stay empty.
  EXPECT_FALSE(def.node.security.enabled);
  EXPECT_NE(error_of(write_config("bad_security.json", R"({"node": {"security": {"enabled": true}}})"))
                .find("node.security.identity_ca must be set"),
            std::string::npos);
  EXPECT_NE(error_of(write_config("bad_security_key.json", R"({"node": {"security": {"ca": "x"}}})"))
                .find("node.security.ca"),
            std::string::npos);
}

}  // namespace
