#include "autopilot/px4_link.hpp"

#include "dds/qos.hpp"
#include "messages/px4_messages.hpp"

namespace hopnav {

Px4Link::Px4Link(dds::Participant& participant, const AutopilotOptions& options, Push push, Drop drop)
    : options_(options), topics_(px4_topics(options)), push_(std::move(push)), drop_(std::move(drop)) {
  if (topics_.aux_is_v1) {
    aux_writer_ = std::make_unique<dds::Px4AuxGlobalPositionWriter>(participant, topics_.aux_global_position,
                                                                     dds::px4_writer_qos());
  } else if (topics_.layout_1_15) {
    global_1_15_writer_ = std::make_unique<dds::Px4GlobalPosition115Writer>(participant, topics_.aux_global_position,
                                                                            dds::px4_writer_qos());
  } else {
    global_writer_ = std::make_unique<dds::Px4GlobalPositionWriter>(participant, topics_.aux_global_position,
                                                                     dds::px4_writer_qos());
  }
  sensor_reader_ = std::make_unique<dds::Px4SensorReader>(
      participant, topics_.sensor_combined, dds::px4_reader_qos(), [this](const px4_msgs::msg::SensorCombined& m) {
        auto d = messages::decode_px4_gyro(m);
        if (!d.value) return drop_(d.reason);
        const std::lock_guard<std::mutex> lock(gyro_mutex_);
        gyro_ = *d.value;
      });
  attitude_reader_ = std::make_unique<dds::Px4AttitudeReader>(
      participant, topics_.attitude, dds::px4_reader_qos(), [this](const px4_msgs::msg::VehicleAttitude& m) {
        Eigen::Vector3d rates;
        {
          const std::lock_guard<std::mutex> lock(gyro_mutex_);
          rates = gyro_;
        }
        auto d = messages::decode_px4_attitude(m, rates);
        d.value ? push_(*d.value) : drop_(d.reason);
      });
  if (topics_.layout_1_15) {
    local_position_1_15_reader_ = std::make_unique<dds::Px4LocalPosition115Reader>(
        participant, topics_.local_position, dds::px4_reader_qos(),
        [this](const px4_msgs_1_15::msg::VehicleLocalPosition& m) { take_height(messages::decode_px4_height(m)); });
  } else {
    local_position_reader_ = std::make_unique<dds::Px4LocalPositionReader>(
        participant, topics_.local_position, dds::px4_reader_qos(),
        [this](const px4_msgs::msg::VehicleLocalPosition& m) { take_height(messages::decode_px4_height(m)); });
  }
}

void Px4Link::take_height(const messages::Decoded<AltitudeInput>& d) { d.value ? push_(*d.value) : drop_(d.reason); }

void Px4Link::close_inputs() {
  local_position_reader_.reset();
  local_position_1_15_reader_.reset();
  attitude_reader_.reset();
  sensor_reader_.reset();
}

void Px4Link::publish(const Estimate& e) {
  if (!messages::is_px4_fix(e)) return;
  if (aux_writer_) {
    aux_writer_->write(messages::to_px4_aux_global_position(e, options_.source_id));
  } else if (global_1_15_writer_) {
    global_1_15_writer_->write(messages::to_px4_1_15_global_position(e));
  } else {
    global_writer_->write(messages::to_px4_global_position(e));
  }
}

}  // namespace hopnav
