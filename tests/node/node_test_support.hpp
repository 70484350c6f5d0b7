#pragma once
// What the node tests share: paths of the built programs, a subscriber of a
// node's outputs that counts and keeps what it heard, and a unique DDS domain
// per test process (support/dds_domain.hpp).
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <functional>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dds/ros_endpoints.hpp"
#include "dds/qos.hpp"
#include "geographic_msgs/msg/GeoPoseWithCovarianceStampedPubSubTypes.h"
#include "hopnav_msgs/msg/RegistrationStatusPubSubTypes.h"
#include "messages/stamp.hpp"
#include "hopnav/config/json_reader.hpp"
#include "node_config.hpp"
#include "sensor_msgs/msg/NavSatFixPubSubTypes.h"
#include "sensor_msgs/msg/NavSatStatus.h"
#include "support/test_data.hpp"

namespace hopnav::test {

inline std::string program(const std::string& name) { return std::string(HOPNAV_BIN_DIR) + "/" + name; }
inline std::string default_config() { return repo_path("config/default.json"); }

// Where the running test's nodes keep their flight logs (never the repository's).
inline std::string flight_log_dir() {
  const auto* unit = testing::UnitTest::GetInstance();
  const auto* info = unit->current_test_info();
  // In SetUpTestSuite there is a suite but no test yet: the suite's folder.
  std::string name = info ? std::string(info->test_suite_name()) + "_" + info->name()
                          : std::string(unit->current_test_suite()->name());
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  return testing::TempDir() + "flights_" + name;
}

// The node program's command line with `args`, its flight logs in flight_log_dir().
inline std::vector<std::string> node_command(std::vector<std::string> args) {
  args.insert(args.begin(), program("hopnav-node"));
  args.insert(args.end(), {"--flight-log", flight_log_dir()});
  return args;
}

inline NodeConfig node_config(int domain, const std::string& ns = "uav0") {
  NodeConfig c = NodeConfig::load(default_config());
  c.node.domain_id = domain;
  c.node.vehicle_namespace = ns;
  return c;
}

// The port a node chose (--http-port 0), from the line it logs; -1 if it
// did not say within `timeout`.
inline int port_from_log(const std::string& log, std::chrono::milliseconds timeout) {
  const std::regex line("HTTP on http://127\\.0\\.0\\.1:([0-9]+)/");
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    std::ifstream in(log);
    for (std::string l; std::getline(in, l);) {
      std::smatch m;
      if (std::regex_search(l, m, line)) return std::stoi(m[1]);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // polling a file another process writes
  }
  return -1;
}

// A node configuration derived from config/default.json, written to the test's
// temporary folder as NAME.json (paths made absolute, since the file moves),
// after `change` edited its JSON. Returns the file's path.
inline std::string write_node_config(const std::string& name, const std::function<void(nlohmann::json&)>& change) {
  nlohmann::json j = read_json_file(default_config());
  j["map"]["rasters"] = {demo_map_raster()};
  j["node"]["profiles_file"] = repo_path("config/fastdds_profiles.xml");
  j["http"]["web_root"] = repo_path("web");
  change(j);
  const std::string file = testing::TempDir() + name + ".json";
  std::ofstream(file) << j.dump(2);
  return file;
}

// Everything a node publishes for one namespace, as received.
class OutputRecorder {
 public:
  OutputRecorder(dds::Participant& participant, const NodeOptions& n)
      : poses_(participant, dds_topic_name(n.vehicle_namespace, n.topics.geopose), dds::reliable_reader_qos(100),
               [this](const geographic_msgs::msg::GeoPoseWithCovarianceStamped& m) { keep(geoposes, m); }),
        fixes_(participant, dds_topic_name(n.vehicle_namespace, n.topics.fix), dds::reliable_reader_qos(100),
               [this](const sensor_msgs::msg::NavSatFix& m) { keep(fixes, m); }),
        status_(participant, dds_topic_name(n.vehicle_namespace, n.topics.status), dds::reliable_reader_qos(100),
                [this](const hopnav_msgs::msg::RegistrationStatus& m) { keep(statuses, m); }) {}

  bool wait_matched(std::chrono::milliseconds timeout) const {
    return poses_.matched().wait_for(1, timeout) && fixes_.matched().wait_for(1, timeout) &&
           status_.matched().wait_for(1, timeout);
  }
  // Waits until `count` statuses arrived.
  bool wait_statuses(size_t count, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return arrived_.wait_for(lock, timeout, [&] { return statuses.size() >= count; });
  }
  // Waits until a status of the frame stamped t_ns arrived.
  bool wait_for_stamp(std::int64_t t_ns, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return arrived_.wait_for(lock, timeout, [&] { return status_at(t_ns) != nullptr; });
  }
  // The status of the frame stamped t_ns (call with the lock held), or null.
  const hopnav_msgs::msg::RegistrationStatus* status_at(std::int64_t t_ns) const {
    for (const auto& s : statuses) {
      if (messages::to_nanoseconds(s.header().stamp()) == t_ns) return &s;
    }
    return nullptr;
  }
  std::unique_lock<std::mutex> lock() { return std::unique_lock<std::mutex>(mutex_); }

  std::vector<geographic_msgs::msg::GeoPoseWithCovarianceStamped> geoposes;
  std::vector<sensor_msgs::msg::NavSatFix> fixes;
  std::vector<hopnav_msgs::msg::RegistrationStatus> statuses;

 private:
  template <typename T>
  void keep(std::vector<T>& into, const T& m) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      into.push_back(m);
    }
    arrived_.notify_all();
  }

  std::mutex mutex_;
  std::condition_variable arrived_;
  dds::GeoPoseReader poses_;
  dds::FixReader fixes_;
  dds::StatusReader status_;
};

}  // namespace hopnav::test
