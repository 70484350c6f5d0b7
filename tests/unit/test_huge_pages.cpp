// Every hopnav program runs itself on huge pages (cli/huge_pages.hpp): once
// with glibc.malloc.hugetlb=1 added to GLIBC_TUNABLES, the user's own
// tunables kept, and not at all with HOPNAV_HUGE_PAGES=0.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

namespace {

// The probe's "key=value" lines, run with `environment` before it.
std::map<std::string, std::string> probe(const std::string& environment) {
  const std::string command = "env -u GLIBC_TUNABLES -u HOPNAV_HUGE_PAGES " + environment + " " HOPNAV_PROBE_BIN;
  std::map<std::string, std::string> out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  std::array<char, 512> line{};
  while (std::fgets(line.data(), line.size(), pipe) != nullptr) {
    std::string text(line.data());
    if (!text.empty() && text.back() == '\n') text.pop_back();
    const size_t eq = text.find('=');
    if (eq != std::string::npos) out[text.substr(0, eq)] = text.substr(eq + 1);
  }
  out["exit"] = std::to_string(::pclose(pipe));
  return out;
}

bool kernel_gives_huge_pages() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string setting;
  std::getline(in, setting);
  return !setting.empty() && setting.find("[never]") == std::string::npos;
}

TEST(HugePages, ProgramsRunThemselvesOnceWithTheMallocTunable) {
  if (!kernel_gives_huge_pages()) GTEST_SKIP() << "this kernel gives no transparent huge pages";
  const auto plain = probe("");
  EXPECT_EQ(plain.at("exit"), "0");
  EXPECT_EQ(plain.at("tunables"), "glibc.malloc.hugetlb=1");
  // The 64 MiB buffer lies mostly on 2 MiB pages (its ends may not).
  EXPECT_GE(std::stol(plain.at("huge_kib")), 32L << 10);
  // The user's other tunables are kept, and their own choice of this one wins.
  EXPECT_EQ(probe("GLIBC_TUNABLES=glibc.malloc.arena_max=2").at("tunables"),
            "glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1");
  EXPECT_EQ(probe("GLIBC_TUNABLES=glibc.malloc.hugetlb=0").at("tunables"), "glibc.malloc.hugetlb=0");
}

TEST(HugePages, TurnedOffTheProgramRunsAsItStarted) {
  const auto off = probe("HOPNAV_HUGE_PAGES=0");
  EXPECT_EQ(off.at("exit"), "0");
  EXPECT_EQ(off.at("tunables"), "");
  EXPECT_EQ(std::stol(off.at("huge_kib")), 0L);
}

}  // namespace
