#include "dds/qos.hpp"

namespace hopnav::dds {

using namespace eprosima::fastdds::dds;

namespace {
template <typename Qos>
Qos with(Qos qos, ReliabilityQosPolicyKind reliability, int depth) {
  qos.reliability().kind = reliability;
  qos.durability().kind = VOLATILE_DURABILITY_QOS;
  qos.history().kind = KEEP_LAST_HISTORY_QOS;
  qos.history().depth = depth;
  // Memory grows with the samples actually seen (images are large and their
  // size is known only at run time).
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return qos;
}
}  // namespace

DataReaderQos sensor_data_reader_qos() { return with(DATAREADER_QOS_DEFAULT, BEST_EFFORT_RELIABILITY_QOS, kSensorDataDepth); }
DataWriterQos sensor_data_writer_qos() { return with(DATAWRITER_QOS_DEFAULT, BEST_EFFORT_RELIABILITY_QOS, kSensorDataDepth); }
DataReaderQos reliable_reader_qos(int depth) { return with(DATAREADER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, depth); }
DataWriterQos reliable_writer_qos(int depth) { return with(DATAWRITER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, depth); }

DataWriterQos output_writer_qos() {
  DataWriterQos qos = with(DATAWRITER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, kOutputHistoryDepth);
  qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  return qos;
}

DataReaderQos px4_reader_qos() {
  DataReaderQos qos = with(DATAREADER_QOS_DEFAULT, BEST_EFFORT_RELIABILITY_QOS, kPx4ReaderDepth);
  // PX4's types are all fixed-size, so Fast DDS would read a local writer's
  // samples straight from its history (data sharing), which a keep-last-5
  // writer overwrites within a burst: a second of attitude at 50 Hz lost all
  // but five samples. Copied into our own history, a burst is kept.
  qos.data_sharing().off();
  return qos;
}

DataWriterQos px4_writer_qos() {
  DataWriterQos qos = with(DATAWRITER_QOS_DEFAULT, BEST_EFFORT_RELIABILITY_QOS, kPx4Depth);
  qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  return qos;
}

DataReaderQos output_history_reader_qos() {
  DataReaderQos qos = with(DATAREADER_QOS_DEFAULT, RELIABLE_RELIABILITY_QOS, kOutputHistoryDepth);
  qos.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  return qos;
}

}  // namespace hopnav::dds
