#pragma once
// The typed readers and writers of PX4's uXRCE-DDS topics (idl/px4_msgs).
#include "dds/dds_reader.hpp"
#include "dds/dds_writer.hpp"
#include "dds/px4_1_15_types.hpp"
#include "px4_msgs/msg/AuxGlobalPositionPubSubTypes.h"
#include "px4_msgs/msg/SensorCombinedPubSubTypes.h"
#include "px4_msgs/msg/VehicleAttitudePubSubTypes.h"
#include "px4_msgs/msg/VehicleGlobalPositionPubSubTypes.h"
#include "px4_msgs/msg/VehicleLocalPositionPubSubTypes.h"

namespace hopnav::dds {

using Px4AttitudeReader = Reader<px4_msgs::msg::VehicleAttitude, px4_msgs::msg::VehicleAttitudePubSubType>;
using Px4AttitudeWriter = Writer<px4_msgs::msg::VehicleAttitude, px4_msgs::msg::VehicleAttitudePubSubType>;
using Px4SensorReader = Reader<px4_msgs::msg::SensorCombined, px4_msgs::msg::SensorCombinedPubSubType>;
using Px4SensorWriter = Writer<px4_msgs::msg::SensorCombined, px4_msgs::msg::SensorCombinedPubSubType>;
using Px4LocalPositionReader = Reader<px4_msgs::msg::VehicleLocalPosition, px4_msgs::msg::VehicleLocalPositionPubSubType>;
using Px4LocalPositionWriter = Writer<px4_msgs::msg::VehicleLocalPosition, px4_msgs::msg::VehicleLocalPositionPubSubType>;
using Px4GlobalPositionReader =
    Reader<px4_msgs::msg::VehicleGlobalPosition, px4_msgs::msg::VehicleGlobalPositionPubSubType>;
using Px4GlobalPositionWriter =
    Writer<px4_msgs::msg::VehicleGlobalPosition, px4_msgs::msg::VehicleGlobalPositionPubSubType>;
using Px4LocalPosition115Reader = Reader<px4_msgs_1_15::msg::VehicleLocalPosition, Px4LocalPosition115Type>;
using Px4LocalPosition115Writer = Writer<px4_msgs_1_15::msg::VehicleLocalPosition, Px4LocalPosition115Type>;
using Px4GlobalPosition115Reader = Reader<px4_msgs_1_15::msg::VehicleGlobalPosition, Px4GlobalPosition115Type>;
using Px4GlobalPosition115Writer = Writer<px4_msgs_1_15::msg::VehicleGlobalPosition, Px4GlobalPosition115Type>;
using Px4AuxGlobalPositionReader = Reader<px4_msgs::msg::AuxGlobalPosition, px4_msgs::msg::AuxGlobalPositionPubSubType>;
using Px4AuxGlobalPositionWriter = Writer<px4_msgs::msg::AuxGlobalPosition, px4_msgs::msg::AuxGlobalPositionPubSubType>;

}  // namespace hopnav::dds
