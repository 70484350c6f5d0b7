#pragma once
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace hopnav::dds {

// ROS 2's QoS presets (rmw_qos_profile_sensor_data / rmw_qos_profile_default):
// sensor data is best effort, keep last 5, volatile; reliable endpoints keep
// last 10, volatile.
constexpr int kSensorDataDepth = 5;
constexpr int kReliableDepth = 10;
// The node's outputs (geo-pose, fix, status) are reliable and transient
// local with this bounded history, so that a tool matched late (an operator's
// echo, a ground station restarted) still gets the recent track: about a
// minute of poses at 2 Hz. Volatile readers match them as well.
constexpr int kOutputHistoryDepth = 120;

eprosima::fastdds::dds::DataReaderQos sensor_data_reader_qos();
eprosima::fastdds::dds::DataWriterQos sensor_data_writer_qos();
eprosima::fastdds::dds::DataReaderQos reliable_reader_qos(int depth = kReliableDepth);
eprosima::fastdds::dds::DataWriterQos reliable_writer_qos(int depth = kReliableDepth);
eprosima::fastdds::dds::DataWriterQos output_writer_qos();
// PX4's uXRCE-DDS endpoints: its writers (/fmu/out) are best effort and
// transient local, its readers (/fmu/in) best effort and volatile. Ours are
// the same: a best-effort volatile reader matches its writers, and our
// writer is what its readers expect of a PX4 writer.
constexpr int kPx4Depth = 5;
// Our readers keep more, in their own history (no data sharing): the agent
// forwards a serial link's samples in bursts.
constexpr int kPx4ReaderDepth = 200;
eprosima::fastdds::dds::DataReaderQos px4_reader_qos();
eprosima::fastdds::dds::DataWriterQos px4_writer_qos();
// A reader asking for the outputs' history (transient local): it matches only
// transient-local writers such as the node's.
eprosima::fastdds::dds::DataReaderQos output_history_reader_qos();

}  // namespace hopnav::dds
