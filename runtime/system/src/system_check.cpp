#include "insd/system/system_check.hpp"

#include <unistd.h>

#include <string>

#include "host_probe.hpp"

namespace insd::sys {

const char* severity_name(Severity severity) {
  switch (severity) {
    case Severity::kOk: return "ok";
    case Severity::kInfo: return "info";
    case Severity::kWarning: return "WARN";
    case Severity::kFailure: return "FAIL";
  }
  return "?";
}

SystemCheck check_system(const insd::config::ServiceConfig& config) { return check_system(config, HostPaths{}); }

SystemCheck check_system(const insd::config::ServiceConfig& config, const HostPaths& host) {
  detail::Findings found;
  detail::check_realtime(config, host, found);
  detail::check_kernel(config, host, found);
  detail::check_devices(config, host, found);

  SystemCheck result;
  result.findings = std::move(found.items);
  std::size_t failures = 0;
  std::size_t warnings = 0;
  result.report = "insd system check of " + (config.path.empty() ? std::string("<config>") : config.path) +
                  " (as uid " + std::to_string(getuid()) + ")\n";
  for (const auto& finding : result.findings) {
    failures += finding.severity == Severity::kFailure;
    warnings += finding.severity == Severity::kWarning;
    std::string tag = severity_name(finding.severity);
    tag.resize(5, ' ');
    result.report += "  " + tag + finding.topic + ": " + finding.text + "\n";
  }
  result.can_run = failures == 0;
  result.report += result.can_run ? "result: can run" : "result: CANNOT run";
  result.report += " (" + std::to_string(failures) + " failures, " + std::to_string(warnings) + " warnings";
  if (result.can_run && warnings > 0) result.report += "; real-time warnings mean normal priority, not failure";
  result.report += ")\n";
  return result;
}

}  // namespace insd::sys
