#pragma once
#include <atomic>
#include <cstdint>
#include <exception>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace hopnav::dds {

// The type support fastddsgen generates, with one change: a payload that
// Fast CDR cannot parse (a malformed or hostile sample from the network) is
// rejected and counted, instead of throwing out of Fast DDS's receive thread
// and ending the process. The generated code catches only
// NotEnoughMemoryException; a bad encapsulation or an out-of-range enum
// throws BadParamException (found by tests/fuzz/fuzz_image_message).
template <typename PubSubType>
class GuardedType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const std::exception&) {
      ++malformed_;
      return false;
    }
  }

  // Samples of this type rejected so far, in this process.
  static std::uint64_t malformed() { return malformed_.load(); }

 private:
  static inline std::atomic<std::uint64_t> malformed_{0};
};

}  // namespace hopnav::dds
