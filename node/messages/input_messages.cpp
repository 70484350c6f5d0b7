#include "messages/input_messages.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "hopnav/core/error.hpp"
#include "messages/ros_frames.hpp"
#include "messages/stamp.hpp"

namespace hopnav::messages {
namespace {
// A unit quaternion from an autopilot is normalised to ~1e-6; farther than
// this it is not an attitude.
constexpr double kMaxQuaternionNormError = 0.01;

struct Encoding {
  const char* name;
  int channels, bytes_per_channel, cv_type, to_grey;  // to_grey: cv::COLOR_* or -1
};
constexpr Encoding kEncodings[] = {
    {"mono8", 1, 1, CV_8UC1, -1},
    {"mono16", 1, 2, CV_16UC1, -1},
    {"rgb8", 3, 1, CV_8UC3, cv::COLOR_RGB2GRAY},
    {"bgr8", 3, 1, CV_8UC3, cv::COLOR_BGR2GRAY},
    {"rgba8", 4, 1, CV_8UC4, cv::COLOR_RGBA2GRAY},
    {"bgra8", 4, 1, CV_8UC4, cv::COLOR_BGRA2GRAY},
};

template <typename T>
Decoded<T> dropped(const std::string& reason) {
  return {std::nullopt, reason};
}
}  // namespace

Decoded<ImageInput> decode_image(const sensor_msgs::msg::Image& msg) {
  const Encoding* enc = nullptr;
  for (const Encoding& e : kEncodings) {
    if (msg.encoding() == e.name) enc = &e;
  }
  if (enc == nullptr) return dropped<ImageInput>("image_unknown_encoding");
  if (msg.width() == 0 || msg.height() == 0) return dropped<ImageInput>("image_empty");
  const std::uint64_t row = static_cast<std::uint64_t>(msg.width()) * enc->channels * enc->bytes_per_channel;
  if (msg.step() < row) return dropped<ImageInput>("image_step_too_small");
  if (static_cast<std::uint64_t>(msg.data().size()) != static_cast<std::uint64_t>(msg.step()) * msg.height()) {
    return dropped<ImageInput>("image_data_size_mismatch");
  }
  // A view of the message's bytes; every path below copies out of it.
  const cv::Mat view(static_cast<int>(msg.height()), static_cast<int>(msg.width()), enc->cv_type,
                     const_cast<std::uint8_t*>(msg.data().data()), msg.step());
  ImageInput out;
  out.t_ns = to_nanoseconds(msg.header().stamp());
  out.arrived = std::chrono::steady_clock::now();
  if (enc->bytes_per_channel == 2) {
    cv::Mat host = view.clone();
    const bool host_big_endian = false;  // x86/ARM Linux
    if ((msg.is_bigendian() != 0) != host_big_endian) {
      for (int y = 0; y < host.rows; ++y) {
        auto* p = host.ptr<std::uint16_t>(y);
        for (int x = 0; x < host.cols; ++x) p[x] = static_cast<std::uint16_t>((p[x] >> 8) | (p[x] << 8));
      }
    }
    host.convertTo(out.grey, CV_8U, 1.0 / 256.0);  // the top 8 bits
  } else if (enc->to_grey < 0) {
    out.grey = view.clone();
  } else {
    cv::cvtColor(view, out.grey, enc->to_grey);
  }
  return {std::move(out), ""};
}

ImuFrame imu_frame_from_string(const std::string& name) {
  if (name == "enu_flu") return ImuFrame::enu_flu;
  if (name == "ned_frd") return ImuFrame::ned_frd;
  throw Error("node: imu_frame '" + name + "' unknown (enu_flu, ned_frd)");
}

Decoded<AttitudeInput> decode_imu(const sensor_msgs::msg::Imu& msg, ImuFrame frame) {
  const auto& o = msg.orientation();
  const auto& w = msg.angular_velocity();
  if (msg.orientation_covariance()[0] == -1.0) return dropped<AttitudeInput>("imu_no_orientation");
  const Eigen::Quaterniond q(o.w(), o.x(), o.y(), o.z());
  if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0) > kMaxQuaternionNormError) {
    return dropped<AttitudeInput>("imu_invalid_orientation");
  }
  const Eigen::Vector3d rates(w.x(), w.y(), w.z());
  if (!rates.allFinite()) return dropped<AttitudeInput>("imu_invalid_rates");
  AttitudeInput out;
  out.t_ns = to_nanoseconds(msg.header().stamp());
  if (frame == ImuFrame::enu_flu) {
    out.attitude = ned_frd_from_enu_flu(q.normalized());
    out.body_rates = flu_to_frd(rates);
  } else {
    out.attitude = q.normalized();
    out.body_rates = rates;
  }
  return {out, ""};
}

bool is_altitude_field(const std::string& f) {
  return f == "monotonic" || f == "amsl" || f == "local" || f == "relative" || f == "terrain" ||
         f == "bottom_clearance";
}

Decoded<AltitudeInput> decode_altitude(const mavros_msgs::msg::Altitude& msg, const std::string& field) {
  float value = 0.0f;
  if (field == "monotonic") value = msg.monotonic();
  else if (field == "amsl") value = msg.amsl();
  else if (field == "local") value = msg.local();
  else if (field == "relative") value = msg.relative();
  else if (field == "terrain") value = msg.terrain();
  else if (field == "bottom_clearance") value = msg.bottom_clearance();
  else throw Error("node: altitude field '" + field + "' unknown");
  if (!std::isfinite(value)) return dropped<AltitudeInput>("altitude_not_finite");
  return {AltitudeInput{to_nanoseconds(msg.header().stamp()), static_cast<double>(value)}, ""};
}

}  // namespace hopnav::messages
