#include "host_probe.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace insd::sys::detail {

std::optional<std::string> read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return text.str();
}

std::optional<std::string> read_first_line(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::string line;
  std::getline(in, line);
  if (in.bad()) return std::nullopt;
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

std::optional<std::int64_t> read_integer(const std::string& path) {
  const auto line = read_first_line(path);
  if (!line) return std::nullopt;
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(line->data(), line->data() + line->size(), value);
  if (ec != std::errc() || end != line->data() + line->size()) return std::nullopt;
  return value;
}

std::optional<std::set<int>> parse_cpu_list(std::string_view text) {
  std::set<int> cpus;
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.remove_suffix(1);
  while (!text.empty()) {
    const auto comma = text.find(',');
    const std::string_view item = text.substr(0, comma);
    text = comma == std::string_view::npos ? std::string_view() : text.substr(comma + 1);
    int first = 0;
    int last = 0;
    auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), first);
    if (ec != std::errc()) return std::nullopt;
    last = first;
    if (end != item.data() + item.size()) {
      if (*end != '-') return std::nullopt;
      auto [end2, ec2] = std::from_chars(end + 1, item.data() + item.size(), last);
      if (ec2 != std::errc() || end2 != item.data() + item.size() || last < first) return std::nullopt;
    }
    for (int cpu = first; cpu <= last; ++cpu) cpus.insert(cpu);
  }
  return cpus;
}

std::optional<bool> has_effective_capability(const std::string& proc_root, int capability) {
  const auto status = read_text(proc_root + "/self/status");
  if (!status) return std::nullopt;
  const auto at = status->find("CapEff:");
  if (at == std::string::npos) return std::nullopt;
  std::istringstream line(status->substr(at + 7));
  std::string hex;
  line >> hex;
  std::uint64_t mask = 0;
  const auto [end, ec] = std::from_chars(hex.data(), hex.data() + hex.size(), mask, 16);
  if (ec != std::errc() || end != hex.data() + hex.size()) return std::nullopt;
  return ((mask >> capability) & 1U) != 0;
}

std::optional<std::string> user_mode_emulator(const std::string& proc_root) {
  std::error_code error;
  const auto program = std::filesystem::read_symlink(proc_root + "/self/exe", error);
  if (error) return std::nullopt;
  const auto executable = std::filesystem::read_symlink(proc_root + "/thread-self/exe", error);
  if (error || executable == program) return std::nullopt;
  return executable.string();
}

std::string preemption_model(std::string_view uname_version, std::optional<std::string> sys_kernel_realtime) {
  if (sys_kernel_realtime && *sys_kernel_realtime == "1") return "PREEMPT_RT";
  if (uname_version.find("PREEMPT_RT") != std::string_view::npos) return "PREEMPT_RT";
  if (uname_version.find("PREEMPT_DYNAMIC") != std::string_view::npos) return "PREEMPT_DYNAMIC";
  // "#1 SMP PREEMPT Debian ...": the whole word, not the prefix of PREEMPT_xxx handled above.
  for (std::size_t at = uname_version.find("PREEMPT"); at != std::string_view::npos;
       at = uname_version.find("PREEMPT", at + 1)) {
    const std::size_t after = at + 7;
    if (after == uname_version.size() || uname_version[after] == ' ') return "PREEMPT";
  }
  return "none/voluntary";
}

}  // namespace insd::sys::detail
