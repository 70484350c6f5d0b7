#pragma once
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <chrono>
#include <string>

#include "dds/dds_participant.hpp"
#include "dds/match_counter.hpp"
#include "hopnav/core/error.hpp"

namespace hopnav::dds {

// A typed DataWriter, deleted with the object.
template <typename Message, typename PubSubType>
class Writer : public eprosima::fastdds::dds::DataWriterListener {
 public:
  Writer(Participant& participant, const std::string& topic_name, const eprosima::fastdds::dds::DataWriterQos& qos)
      : participant_(participant) {
    auto* topic = participant.topic<PubSubType>(topic_name);
    writer_ = participant.publisher()->create_datawriter(topic, qos, this);
    if (writer_ == nullptr) throw Error("dds: cannot create a writer on '" + topic_name + "'");
  }
  ~Writer() override {
    writer_->set_listener(nullptr);
    participant_.publisher()->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool write(const Message& message) { return writer_->write(const_cast<Message*>(&message)); }
  const MatchCounter& matched() const { return matched_; }
  // Reliable writers: waits until every matched reader acknowledged what was
  // written (before the writer goes, or the last samples may never arrive).
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    const eprosima::fastrtps::Duration_t max_wait(static_cast<double>(timeout.count()) / 1000.0);
    return writer_->wait_for_acknowledgments(max_wait) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    matched_.set(status.current_count);
  }

 private:
  Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;  // owned by the publisher, deleted by us
  MatchCounter matched_;
};

}  // namespace hopnav::dds
