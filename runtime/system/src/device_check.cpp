// Do the configured I2C buses, serial devices and CAN interfaces exist, and can we use them?
//
// The keys are those the source plugins declare: imu_i2c `bus`, gps_nmea `device`, imu_can
// `interface`; `ifname` and `can_interface` are accepted for other CAN sources. A source whose
// `transport` replays a log (imu_can's "candump") has no live interface to check.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "host_probe.hpp"

namespace insd::sys::detail {
namespace {

constexpr int kArphrdCan = 280;  // linux/if_arp.h

std::string who(const insd::config::SourceConfig& source) {
  const std::string& name = source.name.empty() ? source.plugin : source.name;
  return "source \"" + name + "\" (" + source.plugin + ")";
}

Severity missing_severity(const insd::config::SourceConfig& source) {
  return source.required ? Severity::kFailure : Severity::kWarning;
}

void check_device_file(const insd::config::SourceConfig& source, const std::string& key, const std::string& path,
                       Findings& out) {
  const std::string what = who(source) + " " + key + " " + path;
  struct stat info{};
  if (stat(path.c_str(), &info) != 0) {
    out.add(missing_severity(source), "device",
            what + " does not exist" +
                (key == "bus" ? " (enable the bus: dtparam=i2c_arm=on, modprobe i2c-dev)"
                              : " (enable the UART: enable_uart=1, and disable the serial console)"));
    return;
  }
  if (access(path.c_str(), R_OK | W_OK) != 0) {
    out.add(missing_severity(source), "device",
            what + " is not readable and writable by uid " + std::to_string(getuid()) + " (owner group gid " +
                std::to_string(info.st_gid) + "; the unit adds the groups i2c and dialout)");
    return;
  }
  if (!S_ISCHR(info.st_mode)) {
    out.add(Severity::kWarning, "device", what + " exists but is not a character device");
    return;
  }
  out.add(Severity::kOk, "device", what + " present and accessible");
}

void check_can_interface(const insd::config::SourceConfig& source, const std::string& key, const std::string& name,
                         const HostPaths& host, Findings& out) {
  const std::string what = who(source) + " " + key + " " + name;
  const std::string dir = host.sys_root + "/class/net/" + name;
  const auto type = read_integer(dir + "/type");
  if (!type) {
    out.add(missing_severity(source), "device",
            what + " does not exist (an MCP2515 HAT: dtoverlay=mcp2515-can0,oscillator=16000000,interrupt=25)");
    return;
  }
  if (*type != kArphrdCan) {
    out.add(missing_severity(source), "device", what + " is not a CAN interface (type " + std::to_string(*type) + ")");
    return;
  }
  const std::string state = read_first_line(dir + "/operstate").value_or("unknown");
  const auto flags = read_first_line(dir + "/flags");
  // IFF_UP (bit 0 of flags): a CAN link without carrier detection may report operstate "unknown".
  const bool up = state == "up" || (flags && (std::strtoul(flags->c_str(), nullptr, 16) & 1U) != 0);
  if (!up)
    out.add(Severity::kWarning, "device",
            what + " is down (" + state + "): insd waits for it; bring it up with ip link set " + name +
                " up type can bitrate 500000");
  else
    out.add(Severity::kOk, "device", what + " present and up");
}

}  // namespace

void check_devices(const insd::config::ServiceConfig& config, const HostPaths& host, Findings& out) {
  std::size_t checked = 0;
  for (const auto& source : config.sources) {
    const auto transport = source.options["transport"].value<std::string>();
    const bool replayed = transport && *transport == "candump";
    for (const char* key : {"bus", "device"}) {
      if (const auto path = source.options[key].value<std::string>(); path && !path->empty()) {
        check_device_file(source, key, *path, out);
        ++checked;
      }
    }
    for (const char* key : {"interface", "ifname", "can_interface"}) {
      if (const auto name = source.options[key].value<std::string>(); name && !name->empty() && !replayed) {
        check_can_interface(source, key, *name, host, out);
        ++checked;
      }
    }
  }
  if (checked == 0) out.add(Severity::kInfo, "device", "no source uses an I2C bus, serial device or CAN interface");
}

}  // namespace insd::sys::detail
