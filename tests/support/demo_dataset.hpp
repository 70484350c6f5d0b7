#pragma once
// The demo scenario rendered once per test program into a temporary folder
// (removed at exit), for the tests that need a whole dataset.
#include <unistd.h>

#include <filesystem>
#include <string>

#include "hopnav/sim/dataset.hpp"
#include "hopnav/sim/simulator.hpp"
#include "support/test_data.hpp"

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

 private:
  std::filesystem::path path_;
};

inline const Dataset& demo_dataset() {
  static const TemporaryFolder folder("hopnav_demo_dataset");
  static const Dataset d = [] {
    simulate(Scenario::load(repo_path("config/scenarios/demo.json")), folder.path(), nullptr);
    return read_dataset(folder.path());
  }();
  return d;
}

}  // namespace hopnav::test
