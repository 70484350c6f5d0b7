#pragma once
// A DDS domain of the test process's own, instead of hand-picked ids: the
// first domain in [kFirstTestDomain, kLastTestDomain] whose lock file no other
// process holds (flock, released when the process ends, even when killed).
// Parallel tests, and the suites of other build trees (build-asan,
// build-tsan) running at the same time, never share a domain. CTest runs
// each test case in a process of its own, so a process needs one domain.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace hopnav::test {

inline constexpr int kFirstTestDomain = 100, kLastTestDomain = 230;  // DDS allows up to 232

inline int test_domain() {
  static const int domain = [] {
    const std::string folder = "/tmp/hopnav-test-domains";
    ::mkdir(folder.c_str(), 0777);
    for (int d = kFirstTestDomain; d <= kLastTestDomain; ++d) {
      const std::string lock = folder + "/" + std::to_string(d) + ".lock";
      const int fd = ::open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // held (fd open) until the process ends
      ::close(fd);
    }
    throw std::runtime_error("no free DDS test domain in " + folder);
  }();
  return domain;
}

}  // namespace hopnav::test
