#include "autopilot/px4_options.hpp"

#include "hopnav/config/json_reader.hpp"

namespace hopnav {

void AutopilotOptions::read(JsonReader& in) {
  kind = in.choice("kind", kind, {"none", "px4"}, "none, or px4: inputs from PX4's /fmu/out topics and fixes to /fmu/in/aux_global_position (docs/node.md, PX4)");
  version = in.choice("version", version, {"1.15", "1.16", "1.17", "1.18"}, "PX4 release, for its topic names and message layouts");
  px4_namespace = in.text("namespace", px4_namespace, "PX4's uXRCE-DDS namespace: topics rt/<namespace>/fmu/...; empty = rt/fmu/...");
  source_id = in.integer("source_id", source_id, 0, 255, "AuxGlobalPosition id: which aux position source of EKF2 this is");
}

nlohmann::json AutopilotOptions::to_json() const {
  return {{"kind", kind}, {"version", version}, {"namespace", px4_namespace}, {"source_id", source_id}};
}

Px4Topics px4_topics(const AutopilotOptions& o) {
  const std::string root = "rt/" + (o.px4_namespace.empty() ? std::string() : o.px4_namespace + "/") + "fmu/";
  // A message whose MESSAGE_VERSION is not 0 has it in its topic's name:
  // VehicleLocalPosition is version 1 from PX4 1.17, AuxGlobalPosition's
  // first version (1.18) is 1.
  const bool local_v1 = o.version == "1.17" || o.version == "1.18";
  Px4Topics t;
  t.attitude = root + "out/vehicle_attitude";
  t.sensor_combined = root + "out/sensor_combined";
  t.local_position = root + "out/vehicle_local_position" + (local_v1 ? "_v1" : "");
  t.aux_is_v1 = o.version == "1.18";
  t.layout_1_15 = o.version == "1.15";
  t.aux_global_position = root + "in/aux_global_position" + (t.aux_is_v1 ? "_v1" : "");
  return t;
}

}  // namespace hopnav
