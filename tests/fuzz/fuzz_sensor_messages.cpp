// sensor_msgs/Imu, mavros_msgs/Altitude and sensor_msgs/NavSatFix from the
// wire (the first byte chooses which): CDR deserialisation and the node's
// validation (NaN, infinities, quaternion norm, unknown orientation).
#include "dds/guarded_type.hpp"
#include "fuzz_support.hpp"
#include "mavros_msgs/msg/AltitudePubSubTypes.h"
#include "messages/input_messages.hpp"
#include "sensor_msgs/msg/ImuPubSubTypes.h"
#include "sensor_msgs/msg/NavSatFixPubSubTypes.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  auto payload = hopnav::fuzz::payload_of(data + 1, size - 1);
  switch (data[0] % 3) {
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
    default: {
      hopnav::dds::GuardedType<sensor_msgs::msg::NavSatFixPubSubType> type;
      sensor_msgs::msg::NavSatFix msg;
      (void)type.deserialize(&payload, &msg);  // the node reads it as it comes: only the parse can fail
      break;
    }
  }
  return 0;
}
