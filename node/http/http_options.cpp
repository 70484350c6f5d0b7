#include "http/http_options.hpp"

#include <filesystem>

#include "hopnav/config/json_reader.hpp"

namespace hopnav {
namespace {
constexpr int kMaxPort = 65535;
constexpr double kMaxSeconds = 86400.0;
}  // namespace

void HttpOptions::read(JsonReader& in, const std::string& base_dir) {
  enabled = in.boolean("enabled", enabled);
  bind_address = in.text("bind_address", bind_address);
  port = in.integer("port", port, 0, kMaxPort);
  max_frame_age_s = in.number("max_frame_age_s", max_frame_age_s, 0.0, kMaxSeconds);
  max_fix_age_s = in.number("max_fix_age_s", max_fix_age_s, 0.0, kMaxSeconds);
  threads = in.integer("threads", threads, 1, 64);
  read_timeout_s = in.number("read_timeout_s", read_timeout_s, 0.1, 600.0);
  write_timeout_s = in.number("write_timeout_s", write_timeout_s, 0.1, 600.0);
  max_body_bytes = in.integer("max_body_bytes", max_body_bytes, 0, 1 << 20);
  max_trajectory_points = in.integer("max_trajectory_points", max_trajectory_points, 1, 1000000);
  web_root = in.text("web_root", web_root);
  if (!web_root.empty() && std::filesystem::path(web_root).is_relative()) {
    web_root = (std::filesystem::path(base_dir) / web_root).lexically_normal().string();
  }
}

nlohmann::json HttpOptions::to_json() const {
  return {{"enabled", enabled},
          {"bind_address", bind_address},
          {"port", port},
          {"max_frame_age_s", max_frame_age_s},
          {"max_fix_age_s", max_fix_age_s},
          {"threads", threads},
          {"read_timeout_s", read_timeout_s},
          {"write_timeout_s", write_timeout_s},
          {"max_body_bytes", max_body_bytes},
          {"max_trajectory_points", max_trajectory_points},
          {"web_root", web_root}};
}

}  // namespace hopnav
