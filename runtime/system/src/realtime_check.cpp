// Can the estimator thread get SCHED_FIFO at the configured priority, and can insd mlockall?
//
// The SCHED_FIFO answer comes from a trial: a short-lived thread asks for the policy and reads it
// back, because the rules (capability, RLIMIT_RTPRIO, the kernel's and the cgroup's RT budget)
// interact in ways no reading of files predicts exactly. The files are then read to say *why*.
// The trial is waited for with a time limit: a machine where a SCHED_FIFO thread stalls gets a
// warning saying so, not a check that never returns.
// mlockall is not tried (it would lock, or with munlockall unlock, the whole calling process);
// its answer is inferred from CAP_IPC_LOCK and RLIMIT_MEMLOCK.
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "host_probe.hpp"

namespace insd::sys::detail {
namespace {

constexpr int kCapIpcLock = 14;  // linux/capability.h
constexpr int kCapSysNice = 23;

constexpr int kReadBackDiffers = -1;  // the call succeeded but the policy read back is not it
constexpr int kNoAnswer = -2;         // the trial thread did not report back in time
// Long enough for a loaded or emulated machine (the trial takes microseconds natively); short
// enough that `insd --check-system` answers rather than hangs when a SCHED_FIFO thread stalls.
constexpr auto kTrialTimeout = std::chrono::seconds(5);

// 0 on success, else the errno of pthread_setschedparam, kReadBackDiffers or kNoAnswer.
int try_fifo(int priority) {
  struct Trial {
    std::mutex mutex;
    std::condition_variable reported;
    bool done = false;
    int result = 0;
  };
  const auto trial = std::make_shared<Trial>();  // shared: a thread that never answers keeps it
  std::thread thread([trial, priority] {
    sched_param param{};
    param.sched_priority = priority;
    int result = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    int policy = 0;
    sched_param back{};
    if (result == 0 && (pthread_getschedparam(pthread_self(), &policy, &back) != 0 || policy != SCHED_FIFO ||
                        back.sched_priority != priority))
      result = kReadBackDiffers;
    {
      const std::lock_guard lock(trial->mutex);
      trial->result = result;
      trial->done = true;
    }
    trial->reported.notify_one();
  });
  std::unique_lock lock(trial->mutex);
  if (!trial->reported.wait_for(lock, kTrialTimeout, [&] { return trial->done; })) {
    thread.detach();  // stuck at real-time priority: joining would hang the check with it
    return kNoAnswer;
  }
  lock.unlock();
  thread.join();
  return trial->result;
}

std::string limit_text(rlim_t value) {
  return value == RLIM_INFINITY ? std::string("unlimited") : std::to_string(value);
}

// The cgroup v1 cpu controller's RT budget of this process's cgroup, when the kernel has
// CONFIG_RT_GROUP_SCHED (then the file exists); cgroup v2 has no RT budget file.
void check_cgroup_rt_budget(const HostPaths& host, Findings& out) {
  const auto cgroups = read_text(host.proc_root + "/self/cgroup");
  if (!cgroups) return;
  std::size_t begin = 0;
  while (begin < cgroups->size()) {
    std::size_t end = cgroups->find('\n', begin);
    if (end == std::string::npos) end = cgroups->size();
    const std::string line = cgroups->substr(begin, end - begin);
    begin = end + 1;
    const auto first = line.find(':');
    const auto second = first == std::string::npos ? std::string::npos : line.find(':', first + 1);
    if (second == std::string::npos) continue;
    const std::string controllers = "," + line.substr(first + 1, second - first - 1) + ",";
    if (controllers.find(",cpu,") == std::string::npos) continue;
    const std::string path = line.substr(second + 1);
    for (const char* mount : {"/fs/cgroup/cpu,cpuacct", "/fs/cgroup/cpu"}) {
      const auto budget = read_integer(host.sys_root + mount + path + "/cpu.rt_runtime_us");
      if (!budget) continue;
      if (*budget == 0)
        out.add(Severity::kWarning, "realtime",
                "the kernel has CONFIG_RT_GROUP_SCHED and cgroup " + path +
                    " has no RT budget (cpu.rt_runtime_us = 0): SCHED_FIFO is refused there; give it "
                    "a budget (echo 950000 > .../cpu.rt_runtime_us, parents first) or run insd in the root cgroup");
      else
        out.add(Severity::kInfo, "realtime",
                "cgroup " + path + " RT budget cpu.rt_runtime_us = " + std::to_string(*budget));
      return;
    }
  }
}

}  // namespace

void check_realtime(const insd::config::ServiceConfig& config, const HostPaths& host, Findings& out) {
  if (const auto emulator = user_mode_emulator(host.proc_root))
    out.add(Severity::kInfo, "realtime",
            "running under user-mode emulation (" + *emulator +
                "): the real-time, kernel and CPU findings describe the host, not the board; run "
                "--check-system on the board itself");
  int priority = config.runtime.priority;
  for (const auto& source : config.sources) priority = std::max(priority, source.priority);
  for (const auto& sink : config.sinks) priority = std::max(priority, sink.priority);

  const auto rt_runtime = read_integer(host.proc_root + "/sys/kernel/sched_rt_runtime_us");
  const auto rt_period = read_integer(host.proc_root + "/sys/kernel/sched_rt_period_us");
  if (rt_runtime && *rt_runtime == 0)
    out.add(Severity::kWarning, "realtime",
            "kernel.sched_rt_runtime_us = 0: no CPU time at all for real-time threads (sysctl "
            "kernel.sched_rt_runtime_us=950000)");
  else if (rt_runtime && *rt_runtime < 0)
    out.add(Severity::kInfo, "realtime", "kernel.sched_rt_runtime_us = -1: real-time threads are never throttled");
  else if (rt_runtime && rt_period)
    out.add(Severity::kInfo, "realtime",
            "RT throttling: real-time threads may use " + std::to_string(*rt_runtime) + " us of every " +
                std::to_string(*rt_period) + " us");
  check_cgroup_rt_budget(host, out);

  if (priority <= 0) {
    out.add(Severity::kOk, "realtime", "no SCHED_FIFO priority configured: every thread runs at normal priority");
  } else {
    const auto nice_cap = has_effective_capability(host.proc_root, kCapSysNice);
    rlimit rtprio{};
    getrlimit(RLIMIT_RTPRIO, &rtprio);
    std::string why = std::string("CAP_SYS_NICE ") + (nice_cap ? (*nice_cap ? "present" : "missing") : "unknown") +
                      ", RLIMIT_RTPRIO " + limit_text(rtprio.rlim_cur);
    const std::string what = "SCHED_FIFO at priority " + std::to_string(priority);
    if (!host.try_realtime) {
      out.add(Severity::kInfo, "realtime", what + " not tried (" + why + ")");
    } else if (const int error = try_fifo(priority); error == 0) {
      out.add(Severity::kOk, "realtime", what + " obtained by a trial thread (" + why + ")");
    } else if (error == kNoAnswer) {
      out.add(Severity::kWarning, "realtime",
              what + ": the trial thread did not come back within " + std::to_string(kTrialTimeout.count()) +
                  " s (" + why + "); a real-time thread stalls on this machine: run insd at normal priority "
                  "(priority = 0) and find out what it waits for");
    } else {
      out.add(Severity::kWarning, "realtime",
              what + " refused" + (error > 0 ? std::string(" (") + std::strerror(error) + ")" : std::string()) +
                  ": " + why +
                  ". insd will run at normal priority and flag it in its Diagnostics. Grant "
                  "CAP_SYS_NICE (the unit's AmbientCapabilities) or LimitRTPRIO=" +
                  std::to_string(priority) + " or more");
    }
  }

  if (!config.runtime.lock_memory) {
    out.add(Severity::kInfo, "memory", "lock_memory = false: mlockall not requested");
    return;
  }
  const auto lock_cap = has_effective_capability(host.proc_root, kCapIpcLock);
  rlimit memlock{};
  getrlimit(RLIMIT_MEMLOCK, &memlock);
  const std::string why = std::string("CAP_IPC_LOCK ") +
                          (lock_cap ? (*lock_cap ? "present" : "missing") : "unknown") + ", RLIMIT_MEMLOCK " +
                          limit_text(memlock.rlim_cur);
  if ((lock_cap && *lock_cap) || memlock.rlim_cur == RLIM_INFINITY)
    out.add(Severity::kOk, "memory", "mlockall possible (" + why + ")");
  else
    out.add(Severity::kWarning, "memory",
            "mlockall will likely fail (" + why +
                " bytes is smaller than insd's memory): page faults may delay the estimator. Grant "
                "CAP_IPC_LOCK or LimitMEMLOCK=infinity");
}

}  // namespace insd::sys::detail
