#pragma once
// A folder of the test program's own under the system's temporary one
// (named by a stem and the process id, so that parallel tests do not meet),
// removed with everything in it when the object goes.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace hopnav::test {

class TemporaryFolder {
 public:
  explicit TemporaryFolder(const std::string& stem)
      : path_(std::filesystem::temp_directory_path() / (stem + "_" + std::to_string(::getpid()))) {}
  ~TemporaryFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  std::string path() const { return path_.string(); }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace hopnav::test
