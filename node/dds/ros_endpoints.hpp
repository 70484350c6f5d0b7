#pragma once
// The typed readers and writers of hopnav's topics, named once for the node,
// its tools, tests and benchmarks.
#include "dds/dds_reader.hpp"
#include "dds/dds_writer.hpp"
#include "geographic_msgs/msg/GeoPoseWithCovarianceStampedPubSubTypes.h"
#include "hopnav_msgs/msg/RegistrationStatusPubSubTypes.h"
#include "mavros_msgs/msg/AltitudePubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "sensor_msgs/msg/ImuPubSubTypes.h"
#include "sensor_msgs/msg/NavSatFixPubSubTypes.h"

namespace hopnav::dds {

using ImageReader = Reader<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType>;
using ImageWriter = Writer<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType>;
using ImuReader = Reader<sensor_msgs::msg::Imu, sensor_msgs::msg::ImuPubSubType>;
using ImuWriter = Writer<sensor_msgs::msg::Imu, sensor_msgs::msg::ImuPubSubType>;
using AltitudeReader = Reader<mavros_msgs::msg::Altitude, mavros_msgs::msg::AltitudePubSubType>;
using AltitudeWriter = Writer<mavros_msgs::msg::Altitude, mavros_msgs::msg::AltitudePubSubType>;
using FixReader = Reader<sensor_msgs::msg::NavSatFix, sensor_msgs::msg::NavSatFixPubSubType>;
using FixWriter = Writer<sensor_msgs::msg::NavSatFix, sensor_msgs::msg::NavSatFixPubSubType>;
using GeoPoseReader = Reader<geographic_msgs::msg::GeoPoseWithCovarianceStamped,
                             geographic_msgs::msg::GeoPoseWithCovarianceStampedPubSubType>;
using GeoPoseWriter = Writer<geographic_msgs::msg::GeoPoseWithCovarianceStamped,
                             geographic_msgs::msg::GeoPoseWithCovarianceStampedPubSubType>;
using StatusReader = Reader<hopnav_msgs::msg::RegistrationStatus, hopnav_msgs::msg::RegistrationStatusPubSubType>;
using StatusWriter = Writer<hopnav_msgs::msg::RegistrationStatus, hopnav_msgs::msg::RegistrationStatusPubSubType>;

}  // namespace hopnav::dds
