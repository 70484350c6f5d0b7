#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "autopilot/px4_options.hpp"
#include "dds/dds_participant.hpp"
#include "hopnav/config/hop_config.hpp"
#include "http/http_options.hpp"

namespace hopnav {
class JsonReader;

constexpr int kMaxDomainId = 232;  // DDS: port numbers overflow above it

// Topic names relative to the vehicle namespace; the DDS name is
// "rt/<namespace>/<name>", as ROS 2 maps "/<namespace>/<name>".
struct TopicOptions {
  std::string image = "camera/image_raw";
  std::string imu = "imu/data";
  std::string altitude = "altitude";
  std::string gps = "gps/fix";  // optional GPS input, for comparison only
  std::string geopose = "hop/geopose";
  std::string fix = "hop/fix";
  std::string status = "hop/status";

  void read(JsonReader& in);
  nlohmann::json to_json() const;
};

// The DDS side of the node ("node" in the configuration file).
struct NodeOptions {
  int domain_id = 0;
  std::string vehicle_namespace = "uav0";
  TopicOptions topics;
  std::string profiles_file;  // Fast DDS XML profiles, relative to the config file
  std::string participant_profile;
  std::string altitude_field = "relative";  // mavros_msgs/Altitude field used as height above ground
  std::string imu_frame = "enu_flu";        // enu_flu (ROS, MAVROS) or ned_frd
  bool subscribe_gps = true;
  std::vector<std::string> fleet;           // other vehicles' namespaces whose geo-poses are followed
  dds::SecurityOptions security;            // authentication, access control, encryption (off)
  AutopilotOptions autopilot;               // PX4 directly over DDS (off)

  void read(JsonReader& in, const std::string& base_dir);
  nlohmann::json to_json() const;
  dds::ParticipantOptions participant(const std::string& name) const;
};

// "rt/<namespace>/<relative>" (no namespace: "rt/<relative>").
std::string dds_topic_name(const std::string& vehicle_namespace, const std::string& relative);

// A node's whole configuration file: the library's (HopConfig: registration,
// localiser, camera, pipeline, flight log) plus "node" and "http".
struct NodeConfig {
  HopConfig hop;
  NodeOptions node;
  HttpOptions http;

  static NodeConfig load(const std::string& file);
  // The same from a parsed document; relative paths resolve from base_dir.
  static NodeConfig from_json(nlohmann::json j, const std::string& base_dir);
  nlohmann::json to_json() const;
};

}  // namespace hopnav
