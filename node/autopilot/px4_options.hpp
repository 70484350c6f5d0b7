#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace hopnav {
class JsonReader;

// The autopilot the node talks to directly over DDS ("node.autopilot").
// "px4": the inputs come from PX4's /fmu/out topics (attitude, gyro, height)
// instead of the ROS 2 IMU and altitude topics, and every fix also goes to
// /fmu/in/aux_global_position for EKF2 to fuse; the images and the ROS 2
// outputs stay as they are.
struct AutopilotOptions {
  std::string kind = "none";       // "none" or "px4"
  std::string version = "1.16";    // PX4 release: "1.15" to "1.18" (its message layouts)
  // PX4's own namespace (uXRCE-DDS agent -n): topics rt/<namespace>/fmu/...;
  // empty: rt/fmu/... (one vehicle). Not the node's vehicle namespace.
  std::string px4_namespace;
  int source_id = 1;               // AuxGlobalPosition.id: which of EKF2's aux sources this is

  bool enabled() const { return kind == "px4"; }
  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

// The DDS topic names of one PX4 version and namespace.
struct Px4Topics {
  std::string attitude, sensor_combined, local_position;  // PX4's outputs, read
  std::string aux_global_position;                         // written
  bool aux_is_v1 = false;  // AuxGlobalPosition (1.18+); else VehicleGlobalPosition (1.15-1.17)
  // VehicleLocalPosition and VehicleGlobalPosition in 1.15's layout
  // (idl/px4_msgs_1_15), under the same type names.
  bool layout_1_15 = false;
};
Px4Topics px4_topics(const AutopilotOptions& options);

}  // namespace hopnav
