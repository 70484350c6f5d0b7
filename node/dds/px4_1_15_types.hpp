#pragma once
// PX4 1.15's VehicleLocalPosition and VehicleGlobalPosition (idl/px4_msgs_1_15)
// as DDS types.
#include "px4_msgs_1_15/msg/VehicleGlobalPositionPubSubTypes.h"
#include "px4_msgs_1_15/msg/VehicleLocalPositionPubSubTypes.h"

namespace hopnav::dds {

// PX4 1.15's layouts (idl/px4_msgs_1_15) under the type names its agent
// registers for every version: the generated names carry the IDL's own
// module, which keeps the two layouts apart in this program.
struct Px4LocalPosition115Type : px4_msgs_1_15::msg::VehicleLocalPositionPubSubType {
  Px4LocalPosition115Type() { setName("px4_msgs::msg::dds_::VehicleLocalPosition_"); }
};
struct Px4GlobalPosition115Type : px4_msgs_1_15::msg::VehicleGlobalPositionPubSubType {
  Px4GlobalPosition115Type() { setName("px4_msgs::msg::dds_::VehicleGlobalPosition_"); }
};

}  // namespace hopnav::dds
