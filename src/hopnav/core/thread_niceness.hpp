#pragma once
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace hopnav {

// Sets the calling thread's nice value; false if the system refused it.
// Linux keeps a nice value per thread: setpriority on the thread's own id
// changes this thread only, not the process.
inline bool set_this_thread_niceness(int nice) {
  return setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), nice) == 0;
}

}  // namespace hopnav
