#pragma once
// What the fuzz targets share: splitting one input into parts, a private
// scratch folder per process, and CDR payloads from raw bytes.
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace hopnav::fuzz {

// The input cut at each NUL byte (a part may be empty), at most `max_parts`.
inline std::vector<std::string> split_parts(const uint8_t* data, size_t size, size_t max_parts) {
  std::vector<std::string> parts(1);
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == 0 && parts.size() < max_parts) {
      parts.emplace_back();
    } else {
      parts.back().push_back(static_cast<char>(data[i]));
    }
  }
  parts.resize(max_parts);
  return parts;
}

// A folder of this process's own, emptied on each call.
inline std::string scratch_folder(const char* name) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("hopnav_fuzz_" + std::string(name) + "_" + std::to_string(::getpid())))
                              .string();
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void write_file(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// The bytes as a serialized payload (they start with the CDR encapsulation,
// as on the wire).
inline eprosima::fastrtps::rtps::SerializedPayload_t payload_of(const uint8_t* data, size_t size) {
  eprosima::fastrtps::rtps::SerializedPayload_t p(static_cast<uint32_t>(size));
  if (size > 0) std::memcpy(p.data, data, size);
  p.length = static_cast<uint32_t>(size);
  return p;
}

}  // namespace hopnav::fuzz
