// `insd --check-system FILE`: can the configured set-up run on this board, and how well?
//
// Reports real-time capability (SCHED_FIFO at the configured priority, mlockall, and why not:
// capability, rlimit, the kernel's RT budget), the kernel's preemption model, CPU isolation and
// governor, the clock source, and whether every configured I2C bus, CAN interface and serial
// device exists and is accessible.
//
// Severity policy: a configured device that is missing or inaccessible makes can_run false (the
// source could not deliver data; for a source with `required = false` it is only a warning).
// Real-time trouble is a warning, never a failure: insd then runs at normal priority, says so
// once and flags it in its Diagnostics.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "insd/config/service_config.hpp"

namespace insd::sys {

enum class Severity { kOk, kInfo, kWarning, kFailure };

struct Finding {
  Severity severity = Severity::kInfo;
  std::string topic;  // "realtime", "memory", "kernel", "cpu", "clock", "device"
  std::string text;   // one line: what was found and, when it is not ok, what to do
};

struct SystemCheck {
  std::string report;  // the human-readable report, one finding per line
  bool can_run = true;
  std::vector<Finding> findings;
};

// Where the host's facts are read from. Tests point these at a fake tree; the defaults are the
// real ones. Device paths from the config (e.g. /dev/i2c-1) are always checked as written.
struct HostPaths {
  std::string proc_root = "/proc";
  std::string sys_root = "/sys";
  std::optional<std::string> kernel_version;  // `uname -v`; unset = ask uname(2)
  bool try_realtime = true;                   // probe SCHED_FIFO with a short-lived thread
};

SystemCheck check_system(const insd::config::ServiceConfig& config);
SystemCheck check_system(const insd::config::ServiceConfig& config, const HostPaths& host);

const char* severity_name(Severity severity);

}  // namespace insd::sys
