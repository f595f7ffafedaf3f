// Small readers of /proc and /sys facts, shared by the checks. None of them throws: a missing or
// unreadable file is std::nullopt, and the check says "unknown" rather than guessing.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "insd/system/system_check.hpp"

namespace insd::sys::detail {

// The first line of a text file, without its newline.
std::optional<std::string> read_first_line(const std::string& path);
std::optional<std::string> read_text(const std::string& path);
std::optional<std::int64_t> read_integer(const std::string& path);

// Parses a kernel CPU list ("0-2,5"); std::nullopt when malformed. "" is the empty set.
std::optional<std::set<int>> parse_cpu_list(std::string_view text);

// Bit `capability` (e.g. CAP_SYS_NICE = 23) of CapEff in <proc_root>/self/status.
std::optional<bool> has_effective_capability(const std::string& proc_root, int capability);

// The emulator this process runs under, when it is a user-mode emulator (qemu-aarch64 running an
// arm64 insd on an amd64 host): such an emulator answers <proc_root>/self/exe with the emulated
// program, but /thread-self/exe (which it does not rewrite) with itself. std::nullopt natively.
std::optional<std::string> user_mode_emulator(const std::string& proc_root);

// The findings collected by the checks.
struct Findings {
  std::vector<Finding> items;
  void add(Severity severity, std::string topic, std::string text) {
    items.push_back({severity, std::move(topic), std::move(text)});
  }
};

void check_realtime(const insd::config::ServiceConfig& config, const HostPaths& host, Findings& out);
void check_kernel(const insd::config::ServiceConfig& config, const HostPaths& host, Findings& out);
void check_devices(const insd::config::ServiceConfig& config, const HostPaths& host, Findings& out);

// "PREEMPT_RT", "PREEMPT_DYNAMIC", "PREEMPT" or "none/voluntary", from `uname -v` and
// /sys/kernel/realtime (which reads "1" on PREEMPT_RT kernels).
std::string preemption_model(std::string_view uname_version, std::optional<std::string> sys_kernel_realtime);

}  // namespace insd::sys::detail
