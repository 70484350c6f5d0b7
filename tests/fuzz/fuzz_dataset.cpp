// A dataset folder (meta.json and the four CSV tables), its parts cut from
// the input at NUL bytes: the reader's header, field, number and order checks.
#include "fuzz_support.hpp"
#include "hopnav/core/error.hpp"
#include "hopnav/sim/dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string dir = hopnav::fuzz::scratch_folder("dataset");
  const auto parts = hopnav::fuzz::split_parts(data, size, 5);
  const char* files[] = {"meta.json", "cam0/data.csv", "imu0/data.csv", "alt0/data.csv", "groundtruth/data.csv"};
  for (size_t i = 0; i < parts.size(); ++i) hopnav::fuzz::write_file(dir + "/" + files[i], parts[i]);
  try {
    (void)hopnav::read_dataset(dir);
  } catch (const hopnav::Error&) {
  }
  return 0;
}
