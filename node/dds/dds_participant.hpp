#pragma once
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "dds/dds_security.hpp"
#include "dds/guarded_type.hpp"
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace hopnav::dds {

struct ParticipantOptions {
  int domain_id = 0;
  std::string profiles_file;        // Fast DDS XML profiles; empty: built-in defaults
  std::string participant_profile;  // a participant profile in that file; empty: default QoS
  std::string name = "hopnav";
  SecurityOptions security;         // DDS Security plugins; off by default
};

// One DDS participant with one publisher and one subscriber, created and
// destroyed as a unit (RAII: the destructor deletes every contained entity).
// Topics are made on first use, with their type registered once (guarded:
// malformed samples are dropped and counted, guarded_type.hpp).
class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  template <typename PubSubType>
  eprosima::fastdds::dds::Topic* topic(const std::string& name) {
    return topic_of(name, eprosima::fastdds::dds::TypeSupport(new GuardedType<PubSubType>()));
  }

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }

 private:
  eprosima::fastdds::dds::Topic* topic_of(const std::string& name, eprosima::fastdds::dds::TypeSupport type);

  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;  // owned by the factory, deleted by us
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace hopnav::dds
