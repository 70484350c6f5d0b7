#include "hopnav/cli/huge_pages.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace hopnav::cli {
namespace {
constexpr const char* kTunables = "GLIBC_TUNABLES";
constexpr const char* kHugePagesTunable = "glibc.malloc.hugetlb";
constexpr const char* kSwitch = "HOPNAV_HUGE_PAGES";
constexpr const char* kKernelSetting = "/sys/kernel/mm/transparent_hugepage/enabled";

// The kernel gives no transparent huge pages at all ("[never]" chosen).
bool kernel_refuses_huge_pages() {
  std::ifstream in(kKernelSetting);
  std::string setting;
  std::getline(in, setting);
  return setting.find("[never]") != std::string::npos;
}
}  // namespace

void run_with_huge_pages(char** argv) {
  const char* off = std::getenv(kSwitch);
  if (off != nullptr && std::string(off) == "0") return;
  const char* before = std::getenv(kTunables);
  std::string tunables = before == nullptr ? "" : before;
  // Already set (by us, or by the user to whatever value they chose).
  if (tunables.find(kHugePagesTunable) != std::string::npos || kernel_refuses_huge_pages()) return;
  tunables += (tunables.empty() ? "" : ":") + std::string(kHugePagesTunable) + "=1";
  if (::setenv(kTunables, tunables.c_str(), 1) != 0) return;
  ::execv("/proc/self/exe", argv);
  // Not run again (no /proc, say): go on with 4 KiB pages, as without this.
}

}  // namespace hopnav::cli
