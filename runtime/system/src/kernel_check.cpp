// The kernel facts that bound the estimator's wake-up latency: preemption model, CPU isolation,
// frequency governor and clock source.
#include <sys/utsname.h>

#include <string>

#include "host_probe.hpp"

namespace insd::sys::detail {
namespace {

std::string cpu_list_text(const std::set<int>& cpus) {
  std::string text;
  for (const int cpu : cpus) text += (text.empty() ? "" : ",") + std::to_string(cpu);
  return text.empty() ? "none" : text;
}

void check_preemption(const HostPaths& host, Findings& out) {
  std::string version;
  if (host.kernel_version) {
    version = *host.kernel_version;
  } else if (utsname name{}; uname(&name) == 0) {
    version = std::string(name.release) + " " + name.version;
  }
  const std::string model = preemption_model(version, read_first_line(host.sys_root + "/kernel/realtime"));
  if (model == "PREEMPT_RT")
    out.add(Severity::kOk, "kernel", "preemption model PREEMPT_RT (kernel " + version + ")");
  else
    out.add(Severity::kWarning, "kernel",
            "preemption model " + model + ", not PREEMPT_RT (kernel " + version +
                "): wake-up latency is not bounded; install a PREEMPT_RT kernel for the board");
}

void check_cpus(const insd::config::ServiceConfig& config, const HostPaths& host, Findings& out) {
  const std::string cpu_dir = host.sys_root + "/devices/system/cpu";
  const auto isolated = parse_cpu_list(read_first_line(cpu_dir + "/isolated").value_or(""));
  const auto nohz = parse_cpu_list(read_first_line(cpu_dir + "/nohz_full").value_or(""));
  const auto online = parse_cpu_list(read_first_line(cpu_dir + "/online").value_or(""));
  const int cpu = config.runtime.cpu;
  out.add(Severity::kInfo, "cpu",
          "isolated CPUs: " + (isolated ? cpu_list_text(*isolated) : std::string("unknown")) +
              "; nohz_full: " + (nohz ? cpu_list_text(*nohz) : std::string("unknown")) +
              "; online: " + (online ? cpu_list_text(*online) : std::string("unknown")));
  if (cpu < 0) {
    out.add(Severity::kInfo, "cpu", "[runtime] cpu not set: the estimator thread may run on any CPU");
  } else if (online && !online->empty() && !online->contains(cpu)) {
    out.add(Severity::kWarning, "cpu",
            "[runtime] cpu = " + std::to_string(cpu) + " is not online here (online: " + cpu_list_text(*online) +
                "): the estimator will not be pinned");
  } else if (isolated && isolated->contains(cpu)) {
    out.add(Severity::kOk, "cpu",
            "estimator CPU " + std::to_string(cpu) + " is isolated" +
                (nohz && nohz->contains(cpu) ? " and nohz_full" : " (not nohz_full: add nohz_full=" +
                                                                      std::to_string(cpu) + ")"));
  } else {
    out.add(Severity::kWarning, "cpu",
            "estimator CPU " + std::to_string(cpu) + " is not isolated: add isolcpus=" + std::to_string(cpu) +
                " nohz_full=" + std::to_string(cpu) + " to the kernel command line");
  }

  // The governor of the estimator's CPU, or of CPU 0 when none is configured (all CPUs of a Pi
  // share one clock, so one answers for all).
  const int governed = cpu >= 0 ? cpu : 0;
  const auto governor =
      read_first_line(cpu_dir + "/cpu" + std::to_string(governed) + "/cpufreq/scaling_governor");
  if (!governor)
    out.add(Severity::kInfo, "cpu", "no cpufreq governor on CPU " + std::to_string(governed) +
                                        " (fixed clock, or a virtual machine)");
  else if (*governor == "performance")
    out.add(Severity::kOk, "cpu", "CPU " + std::to_string(governed) + " governor performance");
  else
    out.add(Severity::kWarning, "cpu",
            "CPU " + std::to_string(governed) + " governor " + *governor +
                ": clock changes add latency; set performance (cpupower frequency-set -g performance)");
}

void check_clocksource(const HostPaths& host, Findings& out) {
  const std::string dir = host.sys_root + "/devices/system/clocksource/clocksource0";
  const auto current = read_first_line(dir + "/current_clocksource");
  const std::string available = read_first_line(dir + "/available_clocksource").value_or("unknown");
  if (!current)
    out.add(Severity::kWarning, "clock", "clock source unknown (" + dir + " unreadable)");
  else if (current->find("jiffies") != std::string::npos)
    out.add(Severity::kWarning, "clock",
            "clock source " + *current + ": timestamps have tick resolution; available: " + available);
  else
    out.add(Severity::kOk, "clock", "clock source " + *current + " (available: " + available + ")");
}

}  // namespace

void check_kernel(const insd::config::ServiceConfig& config, const HostPaths& host, Findings& out) {
  check_preemption(host, out);
  check_cpus(config, host, out);
  check_clocksource(host, out);
}

}  // namespace insd::sys::detail
