// PX4's messages: the CDR bytes of what the node sends EKF2, pinned against
// buffers built by hand from px4_msgs' field lists; the inputs' decoding; the
// topic names of each release and namespace.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "autopilot/px4_options.hpp"
#include "dds/px4_1_15_types.hpp"
#include "messages/px4_messages.hpp"
#include "px4_msgs/msg/AuxGlobalPositionPubSubTypes.h"
#include "px4_msgs/msg/VehicleGlobalPositionPubSubTypes.h"
#include "px4_msgs/msg/VehicleLocalPositionPubSubTypes.h"

namespace {

// Little-endian CDR as a field list says it: each value aligned to its own
// size from the start of the body, after the 4-byte encapsulation header.
class HandCdr {
 public:
  HandCdr() : bytes_{0x00, 0x01, 0x00, 0x00} {}  // CDR_LE, no options
  template <typename T>
  HandCdr& put(T value) {
    while ((bytes_.size() - kHeader) % sizeof(T) != 0) bytes_.push_back(0);
    const auto* p = reinterpret_cast<const unsigned char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
    return *this;
  }
  size_t body_size() const { return bytes_.size() - kHeader; }
  const std::vector<unsigned char>& bytes() const { return bytes_; }

 private:
  static constexpr size_t kHeader = 4;
  std::vector<unsigned char> bytes_;
};

template <typename PubSubType, typename Message>
std::vector<unsigned char> serialised(Message m) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  EXPECT_TRUE(type.serialize(&m, &payload));
  return {payload.data, payload.data + payload.length};
}

hopnav::Estimate a_fix() {
  hopnav::Estimate e;
  e.t_ns = 123456789012;  // 123456789 us
  e.accepted = true;
  e.has_position = true;
  e.state = hopnav::TrackState::registered;
  e.position = {47.397742, 8.545594};
  e.covariance_en_m2 = cv::Matx22d(3.5 * 3.5, 0.0, 0.0, 2.0);  // its sigma: 3.5 m
  e.resets = 258;  // a uint8 counter wraps: 2
  return e;
}

const float kNaN = std::numeric_limits<float>::quiet_NaN();

// The serialised sample is the hand-built body, then alignment padding only.
void expect_body(const std::vector<unsigned char>& got, const HandCdr& want) {
  ASSERT_GE(got.size(), want.bytes().size());
  EXPECT_EQ(std::vector<unsigned char>(got.begin(), got.begin() + static_cast<long>(want.bytes().size())), want.bytes());
  for (size_t k = want.bytes().size(); k < got.size(); ++k) EXPECT_EQ(got[k], 0) << k;
}

}  // namespace

// AuxGlobalPosition (PX4 1.18, MESSAGE_VERSION 1): 53 bytes.
TEST(Px4Messages, AuxGlobalPositionBytesAreTheFieldList) {
  HandCdr want;
  want.put<std::uint64_t>(0)            // timestamp: PX4's to fill
      .put<std::uint64_t>(123456789)    // timestamp_sample
      .put<std::uint8_t>(3)             // id
      .put<std::uint8_t>(2)             // source: SOURCE_VISION
      .put<double>(47.397742)           // lat
      .put<double>(8.545594)            // lon
      .put<float>(kNaN)                 // alt
      .put<float>(3.5F)                 // eph
      .put<float>(kNaN)                 // epv
      .put<std::uint8_t>(2);            // lat_lon_reset_counter
  EXPECT_EQ(want.body_size(), 53u);
  const auto got = serialised<px4_msgs::msg::AuxGlobalPositionPubSubType>(
      hopnav::messages::to_px4_aux_global_position(a_fix(), 3));
  expect_body(got, want);
}

// VehicleGlobalPosition (PX4 1.16-1.17) on aux_global_position: 70 bytes.
TEST(Px4Messages, VehicleGlobalPositionBytesAreTheFieldList) {
  HandCdr want;
  want.put<std::uint64_t>(0)          // timestamp
      .put<std::uint64_t>(123456789)  // timestamp_sample
      .put<double>(47.397742)         // lat
      .put<double>(8.545594)          // lon
      .put<float>(kNaN)               // alt
      .put<float>(kNaN)               // alt_ellipsoid
      .put<std::uint8_t>(1)           // lat_lon_valid
      .put<std::uint8_t>(0)           // alt_valid
      .put<float>(0.0F)               // delta_alt
      .put<float>(0.0F)               // delta_terrain
      .put<std::uint8_t>(2)           // lat_lon_reset_counter
      .put<std::uint8_t>(0)           // alt_reset_counter
      .put<std::uint8_t>(0)           // terrain_reset_counter
      .put<float>(3.5F)               // eph
      .put<float>(kNaN)               // epv
      .put<float>(kNaN)               // terrain_alt
      .put<std::uint8_t>(0)           // terrain_alt_valid
      .put<std::uint8_t>(0);          // dead_reckoning
  EXPECT_EQ(want.body_size(), 70u);
  const auto got = serialised<px4_msgs::msg::VehicleGlobalPositionPubSubType>(
      hopnav::messages::to_px4_global_position(a_fix()));
  expect_body(got, want);
}

// VehicleGlobalPosition as PX4 1.15 has it, on the same topic and under the
// same type name: 62 bytes.
TEST(Px4Messages, VehicleGlobalPosition115BytesAreItsFieldList) {
  HandCdr want;
  want.put<std::uint64_t>(0)          // timestamp
      .put<std::uint64_t>(123456789)  // timestamp_sample
      .put<double>(47.397742)         // lat
      .put<double>(8.545594)          // lon
      .put<float>(kNaN)               // alt
      .put<float>(kNaN)               // alt_ellipsoid
      .put<float>(0.0F)               // delta_alt
      .put<std::uint8_t>(2)           // lat_lon_reset_counter
      .put<std::uint8_t>(0)           // alt_reset_counter
      .put<float>(3.5F)               // eph
      .put<float>(kNaN)               // epv
      .put<float>(kNaN)               // terrain_alt
      .put<std::uint8_t>(0)           // terrain_alt_valid
      .put<std::uint8_t>(0);          // dead_reckoning
  EXPECT_EQ(want.body_size(), 62u);
  const auto got = serialised<hopnav::dds::Px4GlobalPosition115Type>(hopnav::messages::to_px4_1_15_global_position(a_fix()));
  expect_body(got, want);
}

// Both 1.15 types go on the wire under PX4's one name for every version.
TEST(Px4Messages, Px4_1_15TypesCarryPx4sTypeNames) {
  EXPECT_EQ(hopnav::dds::Px4GlobalPosition115Type().getName(),
            std::string(px4_msgs::msg::VehicleGlobalPositionPubSubType().getName()));
  EXPECT_EQ(hopnav::dds::Px4LocalPosition115Type().getName(),
            std::string(px4_msgs::msg::VehicleLocalPositionPubSubType().getName()));
  EXPECT_EQ(std::string(hopnav::dds::Px4GlobalPosition115Type().getName()),
            "px4_msgs::msg::dds_::VehicleGlobalPosition_");
}

// 1.15's VehicleLocalPosition, parsed from bytes laid out as its field list
// (dist_bottom before dist_bottom_valid): its distance to the ground.
TEST(Px4Messages, HeightFromAPx4_1_15VehicleLocalPosition) {
  HandCdr in;
  in.put<std::uint64_t>(5000).put<std::uint64_t>(4000);     // timestamp, timestamp_sample
  for (int k = 0; k < 4; ++k) in.put<std::uint8_t>(1);      // xy_valid, z_valid, v_xy_valid, v_z_valid
  in.put<float>(1.0F).put<float>(2.0F).put<float>(-80.0F);  // x, y, z
  in.put<float>(0.0F).put<float>(0.0F).put<std::uint8_t>(0).put<float>(0.0F).put<std::uint8_t>(0);  // delta_xy, ..., z_reset_counter
  for (int k = 0; k < 4; ++k) in.put<float>(0.0F);          // vx, vy, vz, z_deriv
  in.put<float>(0.0F).put<float>(0.0F).put<std::uint8_t>(0).put<float>(0.0F).put<std::uint8_t>(0);  // delta_vxy, ..., vz_reset_counter
  for (int k = 0; k < 7; ++k) in.put<float>(0.0F);          // ax, ay, az, heading, heading_var, unaided_heading, delta_heading
  in.put<std::uint8_t>(0).put<std::uint8_t>(1).put<float>(0.0F);  // heading_reset_counter, heading_good_for_control, tilt_var
  in.put<std::uint8_t>(0).put<std::uint8_t>(0).put<std::uint64_t>(0);  // xy_global, z_global, ref_timestamp
  in.put<double>(0.0).put<double>(0.0).put<float>(0.0F);    // ref_lat, ref_lon, ref_alt
  in.put<float>(72.5F).put<std::uint8_t>(1).put<std::uint8_t>(1);  // dist_bottom, dist_bottom_valid, sensor bitfield
  for (int k = 0; k < 4; ++k) in.put<float>(0.0F);          // eph, epv, evh, evv
  in.put<std::uint8_t>(0);                                  // dead_reckoning
  for (int k = 0; k < 4; ++k) in.put<float>(0.0F);          // vxy_max, vz_max, hagl_min, hagl_max
  std::vector<unsigned char> bytes = in.bytes();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  hopnav::dds::Px4LocalPosition115Type type;
  px4_msgs_1_15::msg::VehicleLocalPosition m;
  ASSERT_TRUE(type.deserialize(&payload, &m));
  const auto d = hopnav::messages::decode_px4_height(m);
  ASSERT_TRUE(d.value) << d.reason;
  EXPECT_DOUBLE_EQ(d.value->altitude_m, 72.5);
  EXPECT_EQ(d.value->t_ns, 4000000);
  m.dist_bottom_valid(false);
  EXPECT_DOUBLE_EQ(hopnav::messages::decode_px4_height(m).value->altitude_m, 80.0);
}

// Only registered fixes go to EKF2: a position the flow carried is its own IMU again.
TEST(Px4Messages, OnlyRegisteredFixesAreSent) {
  hopnav::Estimate e = a_fix();
  EXPECT_TRUE(hopnav::messages::is_px4_fix(e));
  e.state = hopnav::TrackState::predicted;
  EXPECT_FALSE(hopnav::messages::is_px4_fix(e));
  e = a_fix();
  e.accepted = false;
  EXPECT_FALSE(hopnav::messages::is_px4_fix(e));
}

// dist_bottom while valid, else -z; neither valid, NaN or not above the
// ground: dropped with a reason.
TEST(Px4Messages, HeightIsDistBottomElseMinusZ) {
  px4_msgs::msg::VehicleLocalPosition m;
  m.timestamp(5000);
  m.timestamp_sample(4000);
  m.z_valid(true);
  m.z(-80.0F);
  m.dist_bottom_valid(true);
  m.dist_bottom(72.5F);
  auto d = hopnav::messages::decode_px4_height(m);
  ASSERT_TRUE(d.value);
  EXPECT_DOUBLE_EQ(d.value->altitude_m, 72.5);
  EXPECT_EQ(d.value->t_ns, 4000000);  // the sample's time, us -> ns
  m.dist_bottom_valid(false);
  EXPECT_DOUBLE_EQ(hopnav::messages::decode_px4_height(m).value->altitude_m, 80.0);
  m.z_valid(false);
  EXPECT_EQ(hopnav::messages::decode_px4_height(m).reason, "px4_height_invalid");
  m.z_valid(true);
  m.z(3.0F);  // below the take-off point
  EXPECT_EQ(hopnav::messages::decode_px4_height(m).reason, "px4_height_not_above_ground");
  m.z(-80.0F);
  m.timestamp_sample(30962247439172160ULL);  // us: beyond int64 ns (found by fuzz_sensor_messages)
  EXPECT_EQ(hopnav::messages::decode_px4_height(m).reason, "px4_stamp_out_of_range");
}

TEST(Px4Messages, AttitudeIsFrdInNedWithTheLastGyro) {
  px4_msgs::msg::VehicleAttitude m;
  m.timestamp_sample(1000);
  const float h = std::sqrt(0.5F);
  m.q({h, 0.0F, 0.0F, h});  // (w, x, y, z): 90 degrees of yaw
  const auto d = hopnav::messages::decode_px4_attitude(m, Eigen::Vector3d(0.1, 0.2, 0.3));
  ASSERT_TRUE(d.value);
  EXPECT_NEAR(d.value->attitude.w(), h, 1e-6);
  EXPECT_NEAR(d.value->attitude.z(), h, 1e-6);
  EXPECT_DOUBLE_EQ(d.value->body_rates.y(), 0.2);
  EXPECT_EQ(d.value->t_ns, 1000000);
  m.timestamp_sample(~0ULL);
  EXPECT_EQ(hopnav::messages::decode_px4_attitude(m, Eigen::Vector3d::Zero()).reason, "px4_stamp_out_of_range");
  m.timestamp_sample(1000);
  m.q({kNaN, 0.0F, 0.0F, 1.0F});
  EXPECT_EQ(hopnav::messages::decode_px4_attitude(m, Eigen::Vector3d::Zero()).reason, "px4_attitude_invalid");
  m.q({0.5F, 0.0F, 0.0F, 0.0F});
  EXPECT_EQ(hopnav::messages::decode_px4_attitude(m, Eigen::Vector3d::Zero()).reason, "px4_attitude_invalid");
  px4_msgs::msg::SensorCombined g;
  g.gyro_rad({0.0F, kNaN, 0.0F});
  EXPECT_EQ(hopnav::messages::decode_px4_gyro(g).reason, "px4_gyro_not_finite");
}

// _v<N> where the message's version is not 0; a namespace before fmu/.
TEST(Px4Messages, TopicNamesFollowTheReleaseAndNamespace) {
  hopnav::AutopilotOptions o;
  o.kind = "px4";
  o.version = "1.16";
  hopnav::Px4Topics t = hopnav::px4_topics(o);
  EXPECT_EQ(t.attitude, "rt/fmu/out/vehicle_attitude");
  EXPECT_EQ(t.sensor_combined, "rt/fmu/out/sensor_combined");
  EXPECT_EQ(t.local_position, "rt/fmu/out/vehicle_local_position");
  EXPECT_EQ(t.aux_global_position, "rt/fmu/in/aux_global_position");
  EXPECT_FALSE(t.aux_is_v1);
  EXPECT_FALSE(t.layout_1_15);
  o.version = "1.15";  // the same names as 1.16's, in 1.15's own layouts
  t = hopnav::px4_topics(o);
  EXPECT_EQ(t.local_position, "rt/fmu/out/vehicle_local_position");
  EXPECT_EQ(t.aux_global_position, "rt/fmu/in/aux_global_position");
  EXPECT_TRUE(t.layout_1_15);
  EXPECT_FALSE(t.aux_is_v1);
  o.version = "1.17";
  EXPECT_EQ(hopnav::px4_topics(o).local_position, "rt/fmu/out/vehicle_local_position_v1");
  EXPECT_EQ(hopnav::px4_topics(o).aux_global_position, "rt/fmu/in/aux_global_position");
  o.version = "1.18";
  o.px4_namespace = "px4_1";
  t = hopnav::px4_topics(o);
  EXPECT_EQ(t.aux_global_position, "rt/px4_1/fmu/in/aux_global_position_v1");
  EXPECT_EQ(t.attitude, "rt/px4_1/fmu/out/vehicle_attitude");
  EXPECT_TRUE(t.aux_is_v1);
}
