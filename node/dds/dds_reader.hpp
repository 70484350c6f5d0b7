#pragma once
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <functional>
#include <mutex>
#include <string>

#include "dds/dds_participant.hpp"
#include "dds/match_counter.hpp"
#include "hopnav/core/error.hpp"

namespace hopnav::dds {

// A typed DataReader whose samples go to a callback on Fast DDS's receive
// thread (keep it short: convert and queue). Deleted with the object.
template <typename Message, typename PubSubType>
class Reader : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(const Message&)>;

  Reader(Participant& participant, const std::string& topic_name,
         const eprosima::fastdds::dds::DataReaderQos& qos, Callback callback)
      : participant_(participant), callback_(std::move(callback)) {
    auto* topic = participant.topic<PubSubType>(topic_name);
    reader_ = participant.subscriber()->create_datareader(topic, qos, this);
    if (reader_ == nullptr) throw Error("dds: cannot create a reader on '" + topic_name + "'");
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const MatchCounter& matched() const { return matched_; }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    // Each transport (shared memory, UDP) has receive threads of its own
    // that may call this at once: without the lock two of them took into the
    // same sample_, and one bad image was counted three times while a good
    // one came out rejected (seen under load).
    std::lock_guard<std::mutex> lock(take_mutex_);
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) callback_(sample_);
    }
  }

  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    matched_.set(status.current_count);
  }

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  Participant& participant_;
  Callback callback_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;  // owned by the subscriber, deleted by us
  std::mutex take_mutex_;
  Message sample_;  // reused (images are large), under take_mutex_
  MatchCounter matched_;
};

}  // namespace hopnav::dds
