// hopnav-echo: prints a node's outputs, one line per frame (like
// `ros2 topic echo`, but one line): the geo-pose and the registration status.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <vector>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <thread>

#include "hopnav/cli/args.hpp"
#include "dds/ros_endpoints.hpp"
#include "dds/qos.hpp"
#include "geographic_msgs/msg/GeoPoseWithCovarianceStampedPubSubTypes.h"
#include "hopnav_msgs/msg/RegistrationStatusPubSubTypes.h"
#include "hopnav/core/statistics.hpp"
#include "hopnav/geo/geodesy.hpp"
#include "hopnav/sim/dataset.hpp"
#include "messages/stamp.hpp"
#include "node_config.hpp"
#include "node_config_args.hpp"
#include "stop_signal.hpp"

namespace {

using hopnav::dds::GeoPoseReader;
using hopnav::dds::StatusReader;
constexpr std::int64_t kMaxCount = 1000000000;
constexpr double kMaxSeconds = 86400.0;
const char* kUsage = R"(usage: hopnav-echo [--ns NAMESPACE] [--domain N] [--config FILE] [--count N] [--timeout S]
                   [--truth DATASET]

Prints rt/<ns>/hop/geopose (one "pose" line each) and rt/<ns>/hop/status
(one "status" line each), with the node's recent history when it started
late (the outputs are transient local). Prints "hopnav-echo: matched ..."
once both topics have a writer. Stops after N poses (--count), after S s without
any sample (--timeout), or on Ctrl-C. With --truth, each pose also shows its
error against the dataset's ground truth at the same stamp, and the end a
summary. Exit 0 when anything was received.
)";



double seconds(const builtin_interfaces::msg::Time& t) {
  return static_cast<double>(hopnav::messages::to_nanoseconds(t)) * 1e-9;
}

int run(int argc, char** argv) {
  const hopnav::cli::Args args(argc, argv, {"ns", "domain", "config", "count", "timeout", "truth", "help"});
  if (args.has("help")) {
    std::cout << kUsage;
    return 0;
  }
  hopnav::NodeConfig config = hopnav::cli::node_config_from(args);
  hopnav::NodeOptions& n = config.node;
  const auto count = static_cast<std::uint64_t>(args.integer("count", 0, 0, kMaxCount));
  const double timeout_s = args.number("timeout", 0, 0, kMaxSeconds);

  std::map<std::int64_t, std::pair<double, double>> truth;  // stamp -> lat, lon
  if (args.has("truth")) {
    for (const auto& g : hopnav::read_dataset(args.one("truth")).groundtruth) truth[g.t_ns] = {g.lat, g.lon};
  }
  std::vector<double> errors;
  std::mutex print;
  std::atomic<std::uint64_t> poses{0}, statuses{0};
  std::atomic<std::int64_t> last_heard{std::chrono::steady_clock::now().time_since_epoch().count()};
  auto heard = [&] { last_heard = std::chrono::steady_clock::now().time_since_epoch().count(); };
  hopnav::dds::Participant participant(n.participant("hopnav_echo"));
  const std::string& ns = n.vehicle_namespace;
  GeoPoseReader pose_reader(participant, hopnav::dds_topic_name(ns, n.topics.geopose),
                            hopnav::dds::output_history_reader_qos(),
                            [&](const geographic_msgs::msg::GeoPoseWithCovarianceStamped& m) {
                              std::lock_guard<std::mutex> lock(print);
                              const auto& p = m.pose().pose().position();
                              std::printf("pose   t=%.3f lat=%.7f lon=%.7f sigma=%.2f m", seconds(m.header().stamp()),
                                          p.latitude(), p.longitude(), std::sqrt(m.pose().covariance()[0]));
                              const auto it = truth.find(hopnav::messages::to_nanoseconds(m.header().stamp()));
                              if (it != truth.end()) {
                                errors.push_back(hopnav::distance_m({p.latitude(), p.longitude()},
                                                                    {it->second.first, it->second.second}));
                                std::printf(" error=%.1f m", errors.back());
                              }
                              std::printf("\n");
                              std::fflush(stdout);
                              ++poses;
                              heard();
                            });
  StatusReader status_reader(participant, hopnav::dds_topic_name(ns, n.topics.status),
                             hopnav::dds::output_history_reader_qos(), [&](const hopnav_msgs::msg::RegistrationStatus& m) {
                               std::lock_guard<std::mutex> lock(print);
                               std::printf("status t=%.3f state=%s%s%s level=%s md=%.3f psr=%.2f latency=%.1f ms\n",
                                           seconds(m.header().stamp()), m.state().c_str(),
                                           m.reason().empty() ? "" : " reason=", m.reason().c_str(),
                                           m.search_level().c_str(), m.md(), m.psr(), m.latency_total_ms());
                               std::fflush(stdout);
                               ++statuses;
                               heard();
                             });
  hopnav::cli::install_stop_signals();
  bool announced = false;
  while (!hopnav::cli::stop_requested() && (count == 0 || poses < count)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!announced && pose_reader.matched().current() > 0 && status_reader.matched().current() > 0) {
      // Scripts wait for this line before they start a flight (scripts/demo.sh).
      std::lock_guard<std::mutex> lock(print);
      std::printf("hopnav-echo: matched %s and %s\n", hopnav::dds_topic_name(ns, n.topics.geopose).c_str(),
                  hopnav::dds_topic_name(ns, n.topics.status).c_str());
      std::fflush(stdout);
      announced = true;
    }
    const auto idle = std::chrono::steady_clock::now().time_since_epoch().count() - last_heard.load();
    if (timeout_s > 0 && std::chrono::steady_clock::duration(idle) > std::chrono::duration<double>(timeout_s)) break;
  }
  std::lock_guard<std::mutex> lock(print);
  std::printf("hopnav-echo: %llu poses, %llu statuses", static_cast<unsigned long long>(poses.load()),
              static_cast<unsigned long long>(statuses.load()));
  if (!errors.empty()) {
    double sum2 = 0.0;
    for (double e : errors) sum2 += e * e;
    std::printf("; against ground truth: RMSE %.1f m, median %.1f m, max %.1f m over %zu poses",
                std::sqrt(sum2 / static_cast<double>(errors.size())), hopnav::median(errors),
                *std::max_element(errors.begin(), errors.end()), errors.size());
  }
  std::printf("\n");
  return poses + statuses > 0 ? 0 : 2;
}
}  // namespace

int main(int argc, char** argv) { return hopnav::cli::run_main("hopnav-echo", argc, argv, run); }
