// Shared by the DDS Security tests: the test PKI (made once per test process into a temporary
// folder by deploy/dds-security/make-test-pki.sh, removed at exit), the secure sink's options,
// the other identities as processes, and Cyclone's log lines of this process.
#pragma once

#include <dds/dds.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "../dds/dds_test_support.hpp"
#include "insd/dds/security.hpp"

namespace insd::dds::test {

struct Pki {
  std::string dir;        // "" when it could not be made
  std::string ns;         // the namespace its permissions are written for
  std::string skip_reason;
  ~Pki() {
    std::error_code ec;
    if (!dir.empty()) std::filesystem::remove_all(dir, ec);
  }
};

// The PKI of this test process; skip_reason says why there is none (openssl or Cyclone's
// security plugins missing), and a script failure is a test failure, not a skip.
inline const Pki& pki() {
  static Pki p = [] {
    Pki made;
    made.ns = "sec" + std::to_string(getpid());
    if (std::system("openssl version >/dev/null 2>&1") != 0) {
      made.skip_reason = "openssl is not installed: cannot make the test PKI";
      return made;
    }
    if (!find_security_plugin_dir()) {
      made.skip_reason = "Cyclone DDS's security plugins (libdds_security_*.so) are not installed";
      return made;
    }
    std::string tmpl = (std::filesystem::temp_directory_path() / "insd_pki_XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) return made;
    const std::string script = env_or("INSD_SOURCE_DIR", INSD_TEST_SOURCE_DIR) + "/deploy/dds-security/make-test-pki.sh";
    auto child = spawn_process({"/bin/sh", script, tmpl, "--namespace", made.ns, "--days", "2"}, true,
                               /*host_program=*/true);
    if (child->wait_for(std::chrono::seconds(120)) && child->succeeded()) {
      made.dir = tmpl;
    } else {
      for (const auto& l : child->error_lines()) ADD_FAILURE() << "make-test-pki.sh: " << l;
      std::error_code ec;
      std::filesystem::remove_all(tmpl, ec);
    }
    return made;
  }();
  return p;
}

#define INSD_REQUIRE_PKI()                                                      \
  do {                                                                          \
    if (!::insd::dds::test::pki().skip_reason.empty()) {                        \
      GTEST_SKIP() << ::insd::dds::test::pki().skip_reason;                     \
    }                                                                           \
    ASSERT_FALSE(::insd::dds::test::pki().dir.empty()) << "no test PKI";        \
  } while (0)

// The dds sink's options with DDS Security on as identity `who`, nav_state only.
inline toml::table secure_sink_options(const std::string& who = "insd") {
  toml::table t = sink_options(pki().ns);
  toml::table security;
  security.insert("dir", pki().dir);
  security.insert("identity", who);
  t.insert("security", std::move(security));
  toml::array topics;
  topics.push_back("nav_state");
  t.insert("topics", std::move(topics));
  return t;
}

// insd-echo on nav_state as identity `who` of `dir` (no security when dir is ""), stderr kept.
inline std::unique_ptr<Child> spawn_secure_echo(const std::string& dir, const std::string& who,
                                                std::vector<std::string> extra) {
  std::vector<std::string> args = {"--namespace", pki().ns, "--topic", "nav_state", "--json"};
  if (!dir.empty()) args.insert(args.end(), {"--security-dir", dir, "--identity", who});
  args.insert(args.end(), extra.begin(), extra.end());
  return spawn_echo(args, true);
}

// secure_peer (tries to read and to publish forged nav_state) as identity `who` of `dir`.
inline std::unique_ptr<Child> spawn_peer(const std::string& dir, const std::string& who, double seconds,
                                         std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {env_or("INSD_BIN_DIR", INSD_TEST_BIN_DIR) + "/secure_peer",
                                   "--domain", std::to_string(test_domain()), "--cyclone-config", loopback_config(),
                                   "--namespace", pki().ns, "--seconds", std::to_string(seconds)};
  if (!dir.empty()) args.insert(args.end(), {"--security-dir", dir, "--identity", who});
  args.insert(args.end(), extra.begin(), extra.end());
  return spawn_process(std::move(args), true);
}

inline bool any_line_has(const std::vector<std::string>& lines, const std::string& text) {
  return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(text) != std::string::npos; });
}

// Cyclone's log lines (errors and warnings, the security refusals among them) of this process
// while it lives; they still go to stderr as well.
class CycloneLog {
 public:
  CycloneLog() { dds_set_log_sink(&CycloneLog::write, this); }
  ~CycloneLog() { dds_set_log_sink(nullptr, nullptr); }
  CycloneLog(const CycloneLog&) = delete;
  CycloneLog& operator=(const CycloneLog&) = delete;
  std::vector<std::string> lines() const {
    std::lock_guard lock(mutex_);
    return lines_;
  }

 private:
  static void write(void* self, const dds_log_data_t* data) {
    auto* log = static_cast<CycloneLog*>(self);
    std::string line(data->message, data->size);
    std::fputs(line.c_str(), stderr);
    std::lock_guard lock(log->mutex_);
    log->lines_.push_back(std::move(line));
  }
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
};

}  // namespace insd::dds::test
