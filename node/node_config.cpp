#include "node_config.hpp"
#include "hopnav/config/paths.hpp"

#include <filesystem>
#include <regex>

#include "hopnav/config/json_reader.hpp"
#include "hopnav/core/error.hpp"

namespace hopnav {
namespace {

// ROS 2 names: letters, digits, underscores, separated by single slashes.
void check_name(const std::string& key, const std::string& name, bool may_be_empty) {
  static const std::regex valid("[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*");
  if (name.empty() && may_be_empty) return;
  if (!std::regex_match(name, valid)) {
    throw Error("config: '" + key + "' = \"" + name + "\" is not a valid ROS 2 name");
  }
}
}  // namespace

void TopicOptions::read(JsonReader& in) {
  struct Topic {
    const char* key;
    std::string* name;
    const char* meaning;
  };
  for (const Topic& t : {Topic{"image", &image, "input: sensor_msgs/Image"}, Topic{"imu", &imu, "input: sensor_msgs/Imu (attitude and body rates)"},
                         Topic{"altitude", &altitude, "input: mavros_msgs/Altitude"}, Topic{"gps", &gps, "input, optional: sensor_msgs/NavSatFix, compared with the estimate, never used"},
                         Topic{"geopose", &geopose, "output: geographic_msgs/GeoPoseWithCovarianceStamped"}, Topic{"fix", &fix, "output: sensor_msgs/NavSatFix"},
                         Topic{"status", &status, "output: hopnav_msgs/RegistrationStatus"}}) {
    const char* key = t.key;
    std::string* value = t.name;
    *value = in.text(key, *value, t.meaning);
    check_name(in.key_path(key), *value, false);
  }
}

nlohmann::json TopicOptions::to_json() const {
  return {{"image", image}, {"imu", imu}, {"altitude", altitude}, {"gps", gps},
          {"geopose", geopose}, {"fix", fix}, {"status", status}};
}

void NodeOptions::read(JsonReader& in, const std::string& base_dir) {
  domain_id = in.integer("domain_id", domain_id, 0, kMaxDomainId, "DDS domain");
  vehicle_namespace = in.text("namespace", vehicle_namespace, "vehicle namespace: topics are rt/<namespace>/<topic>; empty = none");
  check_name(in.key_path("namespace"), vehicle_namespace, true);
  JsonReader t = in.child("topics");
  topics.read(t);
  t.finish();
  profiles_file = resolve_path(in.text("profiles_file", profiles_file, "Fast DDS XML profiles, relative to the config file (loaded explicitly)"), base_dir);
  participant_profile = in.text("participant_profile", participant_profile, "the participant profile used from that file");
  altitude_field = in.choice("altitude_field", altitude_field,
                             {"monotonic", "amsl", "local", "relative", "terrain", "bottom_clearance"}, "the mavros_msgs/Altitude field used as height above ground");
  imu_frame = in.choice("imu_frame", imu_frame, {"enu_flu", "ned_frd"}, "axes of the attitude: enu_flu (ROS, MAVROS) or ned_frd (PX4)");
  subscribe_gps = in.boolean("subscribe_gps", subscribe_gps, "subscribe to the GPS topic (comparison only)");
  fleet = in.texts("fleet", fleet, "other vehicles' namespaces whose geo-poses are followed");
  for (const auto& ns : fleet) check_name(in.key_path("fleet"), ns, false);
  JsonReader sec = in.child("security");
  security.read(sec, base_dir);
  sec.finish();
  JsonReader ap = in.child("autopilot");
  autopilot.read(ap);
  ap.finish();
  check_name(in.key_path("autopilot.namespace"), autopilot.px4_namespace, true);
}

nlohmann::json NodeOptions::to_json() const {
  return {{"domain_id", domain_id},
          {"namespace", vehicle_namespace},
          {"topics", topics.to_json()},
          {"profiles_file", profiles_file},
          {"participant_profile", participant_profile},
          {"autopilot", autopilot.to_json()},
          {"altitude_field", altitude_field},
          {"imu_frame", imu_frame},
          {"subscribe_gps", subscribe_gps},
          {"fleet", fleet},
          {"security", security.to_json()}};
}

dds::ParticipantOptions NodeOptions::participant(const std::string& name) const {
  return {domain_id, profiles_file, participant_profile, name, security};
}

std::string dds_topic_name(const std::string& vehicle_namespace, const std::string& relative) {
  return vehicle_namespace.empty() ? "rt/" + relative : "rt/" + vehicle_namespace + "/" + relative;
}

NodeConfig NodeConfig::load(const std::string& file) {
  const nlohmann::json j = read_json_file(file);
  if (!j.is_object()) throw Error("config: " + file + " is not a JSON object");
  const std::string base = std::filesystem::path(file).parent_path().string();
  return from_json(j, base.empty() ? "." : base);
}

NodeConfig NodeConfig::from_json(nlohmann::json j, const std::string& base_dir) {
  if (!j.is_object()) throw Error("config: not a JSON object");
  NodeConfig c;
  c.hop = HopConfig::from_json(j, base_dir);
  // JsonReader keeps a reference: the sections must outlive it.
  const nlohmann::json empty = nlohmann::json::object();
  const nlohmann::json node = j.value("node", empty), http = j.value("http", empty);
  JsonReader n(node, "node");
  c.node.read(n, base_dir);
  n.finish();
  JsonReader h(http, "http");
  c.http.read(h, base_dir);
  h.finish();
  return c;
}

nlohmann::json NodeConfig::to_json() const {
  nlohmann::json j = hop.to_json();
  j["node"] = node.to_json();
  j["http"] = http.to_json();
  return j;
}

}  // namespace hopnav
