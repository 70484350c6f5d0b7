#pragma once
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace hopnav::dds {

// ROS 2's QoS presets (rmw_qos_profile_sensor_data / rmw_qos_profile_default):
// sensor data is best effort, keep last 5, volatile; outputs are reliable,
// keep last, volatile.
constexpr int kSensorDataDepth = 5;
constexpr int kReliableDepth = 10;

eprosima::fastdds::dds::DataReaderQos sensor_data_reader_qos();
eprosima::fastdds::dds::DataWriterQos sensor_data_writer_qos();
eprosima::fastdds::dds::DataReaderQos reliable_reader_qos(int depth = kReliableDepth);
eprosima::fastdds::dds::DataWriterQos reliable_writer_qos(int depth = kReliableDepth);

}  // namespace hopnav::dds
