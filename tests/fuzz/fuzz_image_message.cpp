// sensor_msgs/Image as it arrives from the wire: CDR deserialisation, the
// node's validation (encodings, sizes, steps) and, for frames it accepts,
// the localiser's pre-processing (attitude compensation, scaling, crop)
// under an attitude and altitude taken from the input's first bytes.
#include <cmath>

#include "dds/guarded_type.hpp"
#include "fuzz_support.hpp"
#include "hopnav/frame/frame_rectifier.hpp"
#include "messages/input_messages.hpp"
#include "sensor_msgs/msg/ImagePubSubTypes.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  constexpr size_t kPose = 4;  // roll, pitch, yaw, altitude: one byte each
  if (size < kPose) return 0;
  hopnav::dds::GuardedType<sensor_msgs::msg::ImagePubSubType> type;  // as the node registers it
  sensor_msgs::msg::Image msg;
  auto payload = hopnav::fuzz::payload_of(data + kPose, size - kPose);
  if (!type.deserialize(&payload, &msg)) return 0;
  const auto decoded = hopnav::messages::decode_image(msg);
  if (!decoded.value) return 0;
  const cv::Mat& grey = decoded.value->grey;
  if (grey.total() > 4096 * 4096) return 0;  // the node's camera size check comes later; keep runs short
  hopnav::CameraOptions camera;
  camera.width = grey.cols;
  camera.height = grey.rows;
  camera.fx = camera.fy = 0.7 * grey.cols + 1.0;
  camera.cx = grey.cols / 2.0;
  camera.cy = grey.rows / 2.0;
  const double roll = (data[0] - 128) / 128.0, pitch = (data[1] - 128) / 128.0, yaw = data[2] / 255.0 * 2 * M_PI;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  const double altitude = 1.0 + data[3] * 10.0;
  constexpr double kPxPerM = 0.5;
  constexpr int kSide = 64;
  (void)hopnav::rectify_frame(grey, camera, q, altitude, kPxPerM, kSide);
  return 0;
}
