#include "dds/dds_participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "hopnav/core/error.hpp"

namespace hopnav::dds {

using namespace eprosima::fastdds::dds;

Participant::Participant(const ParticipantOptions& options) {
  DomainParticipantFactory* factory = DomainParticipantFactory::get_instance();
  if (!options.profiles_file.empty() &&
      factory->load_XML_profiles_file(options.profiles_file) != ReturnCode_t::RETCODE_OK) {
    throw Error("dds: cannot load the XML profiles '" + options.profiles_file + "'");
  }
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw Error("dds: domain id " + std::to_string(options.domain_id) + " is outside 0..232");
  }
  DomainParticipantQos qos = PARTICIPANT_QOS_DEFAULT;
  if (!options.participant_profile.empty() &&
      factory->get_participant_qos_from_profile(options.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw Error("dds: no participant profile '" + options.participant_profile + "' in '" + options.profiles_file + "'");
  }
  qos.name(options.name);
  options.security.apply(qos);
  participant_ = factory->create_participant(options.domain_id, qos);
  if (participant_ == nullptr) {
    throw Error("dds: cannot create a participant on domain " + std::to_string(options.domain_id) +
                (options.security.enabled ? " with DDS Security (Fast DDS's log above names the certificate or "
                                            "document it refused)"
                                          : ""));
  }
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw Error("dds: cannot create the publisher/subscriber");
  }
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

Topic* Participant::topic_of(const std::string& name, TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK &&
      participant_->find_type(type.get_type_name()).empty()) {
    throw Error("dds: cannot register type " + type.get_type_name());
  }
  Topic* topic = participant_->create_topic(name, type.get_type_name(), TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw Error("dds: cannot create topic '" + name + "'");
  topics_[name] = topic;
  return topic;
}

}  // namespace hopnav::dds
