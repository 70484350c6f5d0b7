// Run by test_huge_pages: a program started the way every hopnav program is
// (cli::run_main) prints the GLIBC_TUNABLES it runs with and how much of a
// freshly touched 64 MiB buffer lies on huge pages.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "hopnav/cli/args.hpp"

namespace {
constexpr size_t kBufferBytes = 64U << 20;

long anon_huge_pages_kib() {
  std::ifstream in("/proc/self/smaps_rollup");
  std::string key;
  long kib = 0;
  while (in >> key) {
    if (key == "AnonHugePages:") {
      in >> kib;
      return kib;
    }
    in.ignore(1 << 10, '\n');
  }
  return -1;
}
}  // namespace

int main(int argc, char** argv) {
  return hopnav::cli::run_main("huge-pages-probe", argc, argv, [](int, char**) {
    std::vector<char> buffer(kBufferBytes, 1);  // touched: every page faulted in
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    std::printf("tunables=%s\nhuge_kib=%ld\nchecksum=%d\n", tunables == nullptr ? "" : tunables,
                anon_huge_pages_kib(), static_cast<int>(buffer[kBufferBytes / 2]));
    return 0;
  });
}
