#include "insd/core/realtime.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>

namespace insd::core {

RealtimeOutcome make_current_thread_realtime(int priority, int cpu) {
  RealtimeOutcome out;
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(cpu), &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    out.affinity = rc == 0;
    if (rc != 0)
      out.warning += "could not pin to CPU " + std::to_string(cpu) + ": " + std::strerror(rc) + ". ";
  }
  if (priority > 0) {
    sched_param param{};
    param.sched_priority = priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    if (rc != 0) {
      rlimit lim{};
      getrlimit(RLIMIT_RTPRIO, &lim);
      out.warning += "SCHED_FIFO priority " + std::to_string(priority) + " refused (" +
                     std::strerror(rc) + "; RLIMIT_RTPRIO is " + std::to_string(lim.rlim_cur) +
                     "): grant CAP_SYS_NICE (AmbientCapabilities=CAP_SYS_NICE) or LimitRTPRIO=" +
                     std::to_string(priority) +
                     "; with CONFIG_RT_GROUP_SCHED the cgroup also needs an RT budget. "
                     "Running at normal priority. ";
    }
  }
  int policy = SCHED_OTHER;
  sched_param got{};
  if (pthread_getschedparam(pthread_self(), &policy, &got) == 0) {
    out.fifo = policy == SCHED_FIFO;
    out.priority = out.fifo ? got.sched_priority : 0;
  }
  return out;
}

bool lock_all_memory(std::string& warning) {
  mallopt(M_ARENA_MAX, 1);
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return true;
  const int err = errno;
  rlimit lim{};
  getrlimit(RLIMIT_MEMLOCK, &lim);
  warning = std::string("mlockall failed (") + std::strerror(err) + "; RLIMIT_MEMLOCK is " +
            (lim.rlim_cur == RLIM_INFINITY ? std::string("unlimited") : std::to_string(lim.rlim_cur)) +
            " bytes): grant CAP_IPC_LOCK or LimitMEMLOCK=infinity; memory may be paged.";
  return false;
}

void prefault_stack(std::size_t bytes) {
  // volatile keeps the compiler from optimising the touch away.
  volatile unsigned char* buf = static_cast<volatile unsigned char*>(__builtin_alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) buf[i] = 0;
}

void name_current_thread(const char* name) {
  char shortened[16] = {};  // the kernel's limit, terminator included
  std::memcpy(shortened, name, std::min<std::size_t>(std::strlen(name), sizeof(shortened) - 1));
  pthread_setname_np(pthread_self(), shortened);
}

}  // namespace insd::core
