// sensor_msgs/Imu, mavros_msgs/Altitude, sensor_msgs/NavSatFix and PX4's
// VehicleAttitude, SensorCombined and VehicleLocalPosition from the wire (the
// first byte chooses which): CDR deserialisation and the node's validation
// (NaN, infinities, quaternion norm, unknown orientation, invalid heights).
#include "dds/guarded_type.hpp"
#include "dds/px4_1_15_types.hpp"
#include "fuzz_support.hpp"
#include "mavros_msgs/msg/AltitudePubSubTypes.h"
#include "messages/input_messages.hpp"
#include "messages/px4_messages.hpp"
#include "px4_msgs/msg/SensorCombinedPubSubTypes.h"
#include "px4_msgs/msg/VehicleAttitudePubSubTypes.h"
#include "px4_msgs/msg/VehicleLocalPositionPubSubTypes.h"
#include "sensor_msgs/msg/ImuPubSubTypes.h"
#include "sensor_msgs/msg/NavSatFixPubSubTypes.h"

namespace {
// A VehicleLocalPosition of either layout, parsed and, when it parses, decoded.
template <typename PubSubType, typename Message>
void decode_height(eprosima::fastrtps::rtps::SerializedPayload_t& payload) {
  hopnav::dds::GuardedType<PubSubType> type;
  Message msg;
  if (type.deserialize(&payload, &msg)) (void)hopnav::messages::decode_px4_height(msg);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  auto payload = hopnav::fuzz::payload_of(data + 1, size - 1);
  switch (data[0] % 6) {
    case 0: {
      hopnav::dds::GuardedType<sensor_msgs::msg::ImuPubSubType> type;
      sensor_msgs::msg::Imu msg;
      if (!type.deserialize(&payload, &msg)) return 0;
      (void)hopnav::messages::decode_imu(msg, hopnav::messages::ImuFrame::enu_flu);
      (void)hopnav::messages::decode_imu(msg, hopnav::messages::ImuFrame::ned_frd);
      break;
    }
    case 1: {
      hopnav::dds::GuardedType<mavros_msgs::msg::AltitudePubSubType> type;
      mavros_msgs::msg::Altitude msg;
      if (!type.deserialize(&payload, &msg)) return 0;
      for (const char* field : {"monotonic", "amsl", "local", "relative", "terrain", "bottom_clearance"}) {
        (void)hopnav::messages::decode_altitude(msg, field);
      }
      break;
    }
    case 3: {
      hopnav::dds::GuardedType<px4_msgs::msg::VehicleAttitudePubSubType> type;
      px4_msgs::msg::VehicleAttitude msg;
      if (!type.deserialize(&payload, &msg)) return 0;
      (void)hopnav::messages::decode_px4_attitude(msg, Eigen::Vector3d::Zero());
      break;
    }
    case 4: {
      hopnav::dds::GuardedType<px4_msgs::msg::SensorCombinedPubSubType> type;
      px4_msgs::msg::SensorCombined msg;
      if (!type.deserialize(&payload, &msg)) return 0;
      (void)hopnav::messages::decode_px4_gyro(msg);
      break;
    }
    case 5: {
      // The next choice bit picks the layout: 1.16's or 1.15's.
      if ((data[0] / 6) % 2 == 0) {
        decode_height<px4_msgs::msg::VehicleLocalPositionPubSubType, px4_msgs::msg::VehicleLocalPosition>(payload);
      } else {
        decode_height<hopnav::dds::Px4LocalPosition115Type, px4_msgs_1_15::msg::VehicleLocalPosition>(payload);
      }
      break;
    }
    default: {
      hopnav::dds::GuardedType<sensor_msgs::msg::NavSatFixPubSubType> type;
      sensor_msgs::msg::NavSatFix msg;
      (void)type.deserialize(&payload, &msg);  // the node reads it as it comes: only the parse can fail
      break;
    }
  }
  return 0;
}
