#pragma once
// Where tests find data: the repository's own demo data always; the shared
// real-imagery sets (../shared/data beside the checkout, or $HOPNAV_SHARED_DATA)
// only when present: tests that need them skip with a message otherwise, or
// fail where HOPNAV_REQUIRE_SHARED_DATA=1 says the data must be there (CI:
// a clone without the data beside it would otherwise pass with every
// real-imagery test skipped).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "hopnav/config/hop_config.hpp"

namespace hopnav::test {

// A whole text file (a log, a document); empty when it cannot be read.
inline std::string text_of(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string repo_path(const std::string& relative) {
  return (std::filesystem::path(hopnav::source_dir()) / relative).string();
}

inline std::string demo_map_raster() { return repo_path("data/demo/s2_ref_2016-06-08.tif"); }
inline std::string demo_world_raster() { return repo_path("data/demo/s2_tgt_2016-05-29.tif"); }

inline std::string shared_data_dir() {
  if (const char* env = std::getenv("HOPNAV_SHARED_DATA"); env != nullptr && *env != '\0') return env;
  return (std::filesystem::path(hopnav::source_dir()) / ".." / "shared" / "data").lexically_normal().string();
}

inline std::string shared_path(const std::string& relative) {
  return (std::filesystem::path(shared_data_dir()) / relative).string();
}

// Whether a missing shared data set is a failure rather than a skip.
inline bool shared_data_required() {
  const char* env = std::getenv("HOPNAV_REQUIRE_SHARED_DATA");
  return env != nullptr && std::string(env) == "1";
}

inline bool shared_data_available() {
  return std::filesystem::exists(std::filesystem::path(shared_data_dir()) / "README.md");
}

}  // namespace hopnav::test

// Skips the test (or fails it, see shared_data_required) with `what` when the
// shared data is absent.
#define HOPNAV_SKIP_WITHOUT_SHARED(what)                                                              \
  do {                                                                                                \
    if (hopnav::test::shared_data_required()) FAIL() << what << " (HOPNAV_REQUIRE_SHARED_DATA=1)";   \
    GTEST_SKIP() << what;                                                                             \
  } while (0)

#define HOPNAV_REQUIRE_SHARED_DATA()                                                                 \
  do {                                                                                               \
    if (!hopnav::test::shared_data_available()) {                                                    \
      HOPNAV_SKIP_WITHOUT_SHARED("shared real-imagery data not found at "                            \
                                 << hopnav::test::shared_data_dir() << " (set HOPNAV_SHARED_DATA)"); \
    }                                                                                                \
  } while (0)
