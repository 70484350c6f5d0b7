// Writes the binary seeds of the DDS message targets (serialized as on the
// wire) into tests/fuzz/corpus/: run once by hand when the message types
// change (scripts/fuzz.sh --write-seeds); the files are committed.
#include <filesystem>
#include <fstream>
#include <string>

#include "mavros_msgs/msg/AltitudePubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "sensor_msgs/msg/ImuPubSubTypes.h"
#include "sensor_msgs/msg/NavSatFixPubSubTypes.h"
#include "px4_msgs/msg/SensorCombinedPubSubTypes.h"
#include "px4_msgs/msg/VehicleAttitudePubSubTypes.h"
#include "px4_msgs/msg/VehicleLocalPositionPubSubTypes.h"

namespace {

template <typename PubSubType, typename Message>
void write_seed(const std::string& file, const std::string& prefix, Message m) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  if (!type.serialize(&m, &payload)) throw std::runtime_error("cannot serialize " + file);
  std::filesystem::create_directories(std::filesystem::path(file).parent_path());
  std::ofstream out(file, std::ios::binary);
  out << prefix;
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
}

sensor_msgs::msg::Image image(uint32_t w, uint32_t h, const std::string& encoding, uint32_t channels, int extra_step) {
  sensor_msgs::msg::Image m;
  m.header().frame_id("camera");
  m.header().stamp().sec(12);
  m.width(w);
  m.height(h);
  m.encoding(encoding);
  m.step(w * channels + static_cast<uint32_t>(extra_step));
  std::vector<uint8_t> data(static_cast<size_t>(m.step()) * h);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>((i * 37) & 0xff);
  m.data(data);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "tests/fuzz/corpus";
  const std::string pose = std::string("\x80\x80\x40\x10", 4);  // level, yaw 90 degrees, 161 m
  using sensor_msgs::msg::ImagePubSubType;
  write_seed<ImagePubSubType>(dir + "/fuzz_image_message/mono8", pose, image(32, 24, "mono8", 1, 0));
  write_seed<ImagePubSubType>(dir + "/fuzz_image_message/rgb8_padded", pose, image(16, 12, "rgb8", 3, 4));
  write_seed<ImagePubSubType>(dir + "/fuzz_image_message/bgra8", pose, image(8, 8, "bgra8", 4, 0));
  write_seed<ImagePubSubType>(dir + "/fuzz_image_message/mono16", pose, image(8, 6, "mono16", 2, 0));
  write_seed<ImagePubSubType>(dir + "/fuzz_image_message/short_step", pose, image(8, 6, "mono8", 1, -2));

  sensor_msgs::msg::Imu imu;
  imu.orientation().w(0.7071);
  imu.orientation().z(0.7071);
  imu.angular_velocity().z(0.1);
  write_seed<sensor_msgs::msg::ImuPubSubType>(dir + "/fuzz_sensor_messages/imu", std::string(1, '\0'), imu);
  imu.orientation_covariance()[0] = -1.0;  // orientation unknown
  write_seed<sensor_msgs::msg::ImuPubSubType>(dir + "/fuzz_sensor_messages/imu_unknown", std::string(1, '\0'), imu);
  mavros_msgs::msg::Altitude alt;
  alt.relative(120.5f);
  alt.amsl(300.0f);
  write_seed<mavros_msgs::msg::AltitudePubSubType>(dir + "/fuzz_sensor_messages/altitude", std::string(1, '\1'), alt);
  sensor_msgs::msg::NavSatFix fix;
  fix.latitude(52.78);
  fix.longitude(12.65);
  fix.position_covariance_type(2);
  write_seed<sensor_msgs::msg::NavSatFixPubSubType>(dir + "/fuzz_sensor_messages/navsatfix", std::string(1, '\2'), fix);
  px4_msgs::msg::VehicleAttitude attitude;
  attitude.timestamp_sample(1000000);
  attitude.q({0.7071F, 0.0F, 0.0F, 0.7071F});
  write_seed<px4_msgs::msg::VehicleAttitudePubSubType>(dir + "/fuzz_sensor_messages/px4_attitude", std::string(1, '\3'),
                                                       attitude);
  px4_msgs::msg::SensorCombined gyro;
  gyro.gyro_rad({0.01F, -0.02F, 0.1F});
  write_seed<px4_msgs::msg::SensorCombinedPubSubType>(dir + "/fuzz_sensor_messages/px4_gyro", std::string(1, '\4'), gyro);
  px4_msgs::msg::VehicleLocalPosition position;
  position.z_valid(true);
  position.z(-80.0F);
  position.dist_bottom_valid(true);
  position.dist_bottom(78.0F);
  write_seed<px4_msgs::msg::VehicleLocalPositionPubSubType>(dir + "/fuzz_sensor_messages/px4_height",
                                                            std::string(1, '\5'), position);
  return 0;
}
