// Real-time set-up of threads and memory, with an honest report of what was really obtained.
//
// Where the process lacks the permission (no CAP_SYS_NICE or RLIMIT_RTPRIO for SCHED_FIFO, no
// CAP_IPC_LOCK or RLIMIT_MEMLOCK for mlockall) the calls fail softly: the thread runs at normal
// priority, and the result says what to grant so the caller can warn once and flag it.
#pragma once

#include <cstddef>
#include <string>

#include "insd/core/thread.hpp"

namespace insd::core {

struct RealtimeOutcome {
  bool fifo = false;      // the policy read back is SCHED_FIFO
  int priority = 0;       // the priority read back (0 under SCHED_OTHER)
  bool affinity = false;  // pinned to the requested CPU
  std::string warning;    // empty when everything requested was obtained
};

// Applies SCHED_FIFO at `priority` (1..99; 0 = leave the thread as it is) and, when cpu >= 0,
// pins the calling thread to that CPU. Reads the policy back instead of trusting the call.
RealtimeOutcome make_current_thread_realtime(int priority, int cpu);

// mlockall(MCL_CURRENT | MCL_FUTURE): no page fault of ours is ever served from disk.
// Returns false with a warning naming the missing permission. Limits glibc to one malloc arena
// first: each further arena reserves 64 MB of address space, which MCL_FUTURE counts whole
// against RLIMIT_MEMLOCK (the real-time thread does not allocate, so it contends for nothing).
bool lock_all_memory(std::string& warning);

// Touches `bytes` of stack so its pages are resident before the real-time loop starts.
void prefault_stack(std::size_t bytes = kEstimatorPrefaultBytes);

// Names the calling thread (visible in top -H, ps -L, gdb).
void name_current_thread(const char* name);

}  // namespace insd::core
