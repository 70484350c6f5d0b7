#include "navigation_node.hpp"

#include <cmath>
#include <limits>

#include "dds/qos.hpp"
#include "hopnav/geo/geodesy.hpp"
#include "hopnav/localizer/uncertainty.hpp"
#include "sensor_msgs/msg/NavSatStatus.h"
#include "hopnav/geo/terrain_io.hpp"
#include "messages/output_messages.hpp"
#include "messages/stamp.hpp"

namespace hopnav {
namespace {
constexpr std::int64_t kGpsMatchNs = 500000000;  // a GPS fix this close in time compares with a frame
}  // namespace

NavigationNode::NavigationNode(const NodeConfig& config, const Map& map)
    : config_(config),
      imu_frame_(messages::imu_frame_from_string(config.node.imu_frame)),
      localizer_(map, config.hop, load_map_terrain(config.hop.map, map.grid())) {
  if (config_.hop.flight_log.enabled) {
    flight_log_ = std::make_unique<FlightLog>(
        config_.hop.flight_log, nlohmann::json{{"namespace", config_.node.vehicle_namespace},
                                           {"domain_id", config_.node.domain_id},
                                           {"hopnav_version", HOPNAV_VERSION},
                                           {"preset", config_.hop.preset},
                                           {"map", config_.hop.map.rasters}});
  }
  pipeline_ = std::make_unique<LocalizerPipeline>(localizer_, config_.hop.pipeline,
                                                  [this](const PipelineOutput& out) { publish(out); });
  const NodeOptions& n = config_.node;
  const std::string& ns = n.vehicle_namespace;
  participant_ = std::make_unique<dds::Participant>(n.participant("hopnav_" + (ns.empty() ? "node" : ns)));
  geopose_writer_ = std::make_unique<dds::GeoPoseWriter>(*participant_, dds_topic_name(ns, n.topics.geopose),
                                                    dds::output_writer_qos());
  fix_writer_ = std::make_unique<dds::FixWriter>(*participant_, dds_topic_name(ns, n.topics.fix), dds::output_writer_qos());
  status_writer_ = std::make_unique<dds::StatusWriter>(*participant_, dds_topic_name(ns, n.topics.status),
                                                  dds::output_writer_qos());
  image_reader_ = std::make_unique<dds::ImageReader>(
      *participant_, dds_topic_name(ns, n.topics.image), dds::sensor_data_reader_qos(),
      [this](const sensor_msgs::msg::Image& m) {
        auto d = messages::decode_image(m);
        d.value ? pipeline_->push(std::move(*d.value)) : drop(d.reason);
      });
  if (n.autopilot.enabled()) {
    // One source of attitude and height: two would interleave out of order.
    px4_ = std::make_unique<Px4Link>(
        *participant_, n.autopilot, [this](PipelineInput in) { pipeline_->push(std::move(in)); },
        [this](const std::string& reason) { drop(reason); });
  } else {
    imu_reader_ = std::make_unique<dds::ImuReader>(*participant_, dds_topic_name(ns, n.topics.imu),
                                                   dds::sensor_data_reader_qos(), [this](const sensor_msgs::msg::Imu& m) {
                                                     auto d = messages::decode_imu(m, imu_frame_);
                                                     d.value ? pipeline_->push(*d.value) : drop(d.reason);
                                                   });
    altitude_reader_ = std::make_unique<dds::AltitudeReader>(
        *participant_, dds_topic_name(ns, n.topics.altitude), dds::sensor_data_reader_qos(),
        [this](const mavros_msgs::msg::Altitude& m) {
          auto d = messages::decode_altitude(m, config_.node.altitude_field);
          d.value ? pipeline_->push(*d.value) : drop(d.reason);
        });
  }
  if (n.subscribe_gps) {
    gps_reader_ = std::make_unique<dds::FixReader>(*participant_, dds_topic_name(ns, n.topics.gps),
                                              dds::sensor_data_reader_qos(),
                                              [this](const sensor_msgs::msg::NavSatFix& m) { heard_gps(m); });
  }
  for (const std::string& other : n.fleet) {
    fleet_readers_.push_back(std::make_unique<dds::GeoPoseReader>(
        *participant_, dds_topic_name(other, n.topics.geopose), dds::reliable_reader_qos(),
        [this, other](const geographic_msgs::msg::GeoPoseWithCovarianceStamped& m) { heard_pose(other, m); }));
  }
}

NavigationNode::~NavigationNode() {
  // Readers first (no more input), then the pipeline (drains into the writers).
  if (px4_) px4_->close_inputs();
  fleet_readers_.clear();
  gps_reader_.reset();
  altitude_reader_.reset();
  imu_reader_.reset();
  image_reader_.reset();
  stop();
}

void NavigationNode::start() { pipeline_->start(); }

std::map<std::string, std::uint64_t> NavigationNode::dropped_input() const {
  auto dropped = record_.input_dropped();
  const std::pair<const char*, std::uint64_t> malformed[] = {
      {"image_malformed_cdr", dds::GuardedType<sensor_msgs::msg::ImagePubSubType>::malformed()},
      {"imu_malformed_cdr", dds::GuardedType<sensor_msgs::msg::ImuPubSubType>::malformed()},
      {"altitude_malformed_cdr", dds::GuardedType<mavros_msgs::msg::AltitudePubSubType>::malformed()},
      {"gps_malformed_cdr", dds::GuardedType<sensor_msgs::msg::NavSatFixPubSubType>::malformed()},
      {"px4_attitude_malformed_cdr", dds::GuardedType<px4_msgs::msg::VehicleAttitudePubSubType>::malformed()},
      {"px4_sensor_combined_malformed_cdr", dds::GuardedType<px4_msgs::msg::SensorCombinedPubSubType>::malformed()},
      {"px4_local_position_malformed_cdr",
       dds::GuardedType<px4_msgs::msg::VehicleLocalPositionPubSubType>::malformed()}};
  for (const auto& [reason, n] : malformed) {
    if (n > 0) dropped[reason] = n;
  }
  return dropped;
}
void NavigationNode::stop() {
  pipeline_->stop();
  // What the last frames produced reaches the subscribers before the writers go.
  constexpr std::chrono::seconds kFlushTimeout(2);
  geopose_writer_->wait_for_acknowledgments(kFlushTimeout);
  fix_writer_->wait_for_acknowledgments(kFlushTimeout);
  status_writer_->wait_for_acknowledgments(kFlushTimeout);
}

void NavigationNode::drop(const std::string& reason) { record_.record_input_drop(reason); }

std::map<std::string, VehiclePose> NavigationNode::vehicles() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return vehicles_;
}

void NavigationNode::heard_pose(const std::string& ns, const geographic_msgs::msg::GeoPoseWithCovarianceStamped& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  VehiclePose& v = vehicles_[ns];
  v.vehicle_namespace = ns;
  v.t_ns = messages::to_nanoseconds(m.header().stamp());
  v.lat = m.pose().pose().position().latitude();
  v.lon = m.pose().pose().position().longitude();
  const auto& c = m.pose().covariance();
  v.sigma_m = horizontal_sigma_m(cv::Matx22d(c[0], c[1], c[6], c[7]));
  ++v.poses;
}

void NavigationNode::heard_gps(const sensor_msgs::msg::NavSatFix& m) {
  if (!std::isfinite(m.latitude()) || !std::isfinite(m.longitude()) ||
      m.status().status() < sensor_msgs::msg::NavSatStatus_Constants::STATUS_FIX) {
    drop("gps_no_fix");
    return;
  }
  record_.record_gps(messages::to_nanoseconds(m.header().stamp()), {m.latitude(), m.longitude()});
}

double NavigationNode::gps_distance(std::int64_t t_ns, const LatLon& p) const {
  const auto gps = record_.gps_near(t_ns, kGpsMatchNs);
  return gps ? distance_m(p, gps->position) : std::numeric_limits<double>::quiet_NaN();
}

void NavigationNode::publish(const PipelineOutput& out) {
  const double gps = out.estimate.has_position ? gps_distance(out.estimate.t_ns, out.estimate.position)
                                               : std::numeric_limits<double>::quiet_NaN();
  if (messages::has_new_position(out)) {
    // On disk before on the wire: whatever a subscriber heard survives a
    // crash of the node.
    if (flight_log_) flight_log_->append(track_point(out.estimate, gps));
    const auto pose = messages::to_geopose(out);
    geopose_writer_->write(pose);
    fix_writer_->write(messages::to_navsatfix(out));
    heard_pose(config_.node.vehicle_namespace, pose);
  }
  if (px4_) px4_->publish(out.estimate);
  record_.record(out, gps);
  auto status = messages::to_status(out, dropped_input());
  status.gps_distance_m(gps);
  status_writer_->write(status);
}

}  // namespace hopnav
