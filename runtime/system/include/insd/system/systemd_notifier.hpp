// systemd's service notification protocol (sd_notify), for a `Type=notify` unit with a watchdog.
//
// Every call is a no-op when NOTIFY_SOCKET is unset (insd started from a shell or a test), so the
// runtime calls them unconditionally. The socket is read once at construction: systemd sets it
// before exec and it never changes. Never call these from the real-time thread: sd_notify does a
// sendmsg() on a socket, which may block briefly and allocates the message.
#pragma once

#include <cstdint>
#include <string_view>

namespace insd::sys {

class SystemdNotifier {
 public:
  SystemdNotifier();

  bool enabled() const { return enabled_; }  // NOTIFY_SOCKET set
  void ready();                               // READY=1: every plugin started
  void stopping();                            // STOPPING=1: shutdown begun
  void reloading();                           // RELOADING=1: SIGHUP taken, config being re-read
  void watchdog();                            // WATCHDOG=1: the pipeline is healthy
  void status(std::string_view text);         // STATUS=<text>, shown by `systemctl status`

  // WatchdogSec= of the unit, from sd_watchdog_enabled(); 0 when the watchdog is off. Send
  // watchdog() at least twice per interval (systemd's advice), e.g. every interval / 2.
  std::int64_t watchdog_interval_ns() const { return watchdog_interval_ns_; }

 private:
  void send(const char* state) const;

  bool enabled_ = false;
  std::int64_t watchdog_interval_ns_ = 0;
};

}  // namespace insd::sys
