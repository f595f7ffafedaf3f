// Runs the insd binary as a child process for end-to-end tests: captures stdout+stderr, the exit
// code and how long it took; optionally sends a signal after a delay.
//
// Cross builds: the aarch64 tests run under qemu user-mode emulation, and an arm64 child cannot be
// exec'd directly (binfmt_misc is not mounted), so INSD_TEST_EXEC_WRAPPER (set by ctest in an
// emulated build, e.g. "/usr/bin/qemu-aarch64 -L /") is put in front of every child's argv.
// Emulation is also slower: a wall-clock bound multiplies by time_scale() (INSD_TEST_TIME_SCALE).
#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace insd::test {

struct ProcessResult {
  int exit_code = -1;
  std::string output;
  double seconds = 0.0;
  double seconds_after_signal = -1.0;  // after the last signal sent
};

struct TimedSignal {
  double after_s;  // from the start of the child
  int signal;
};

inline std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v ? v : fallback;
}

inline std::string insd_binary() { return env_or("INSD_BIN_DIR", "build/release/bin") + "/insd"; }
inline std::string source_dir() { return env_or("INSD_SOURCE_DIR", "."); }

// The words of INSD_TEST_EXEC_WRAPPER (split at blanks); empty when the tests run natively.
inline std::vector<std::string> exec_wrapper() {
  std::istringstream words(env_or("INSD_TEST_EXEC_WRAPPER", ""));
  std::vector<std::string> out;
  for (std::string w; words >> w;) out.push_back(w);
  return out;
}

// How much slower than native the programs under test run (1 natively, about 10 under qemu).
inline double time_scale() {
  const double scale = std::atof(env_or("INSD_TEST_TIME_SCALE", "1").c_str());
  return scale >= 1.0 ? scale : 1.0;
}

// Runs argv (behind the exec wrapper, if any), sending each signal at its time (in order). Output
// goes through a pipe. posix_spawn: argv is built before the child exists (nothing allocates
// between fork and exec) and a program that cannot be started is an error here, not exit 127.
inline ProcessResult run_process(const std::vector<std::string>& argv, const std::vector<TimedSignal>& signals) {
  ProcessResult r;
  std::vector<std::string> command = exec_wrapper();
  command.insert(command.end(), argv.begin(), argv.end());
  std::vector<char*> args;
  for (const auto& a : command) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  int fds[2];
  if (pipe(fds) != 0) return r;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (spawned != 0) {
    close(fds[0]);
    r.output = "cannot run " + command.front() + ": " + std::strerror(spawned);
    return r;
  }
  std::thread killer;
  std::chrono::steady_clock::time_point signalled{};
  if (!signals.empty()) {
    killer = std::thread([&] {
      for (const TimedSignal& s : signals) {
        std::this_thread::sleep_until(t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                               std::chrono::duration<double>(s.after_s)));
        signalled = std::chrono::steady_clock::now();
        kill(pid, s.signal);
      }
    });
  }
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) r.output.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  const auto t1 = std::chrono::steady_clock::now();
  if (killer.joinable()) killer.join();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.seconds = std::chrono::duration<double>(t1 - t0).count();
  if (!signals.empty()) r.seconds_after_signal = std::chrono::duration<double>(t1 - signalled).count();
  return r;
}

// Runs argv; if signal_after_s >= 0 sends SIGINT then.
inline ProcessResult run_process(const std::vector<std::string>& argv, double signal_after_s = -1.0) {
  if (signal_after_s < 0) return run_process(argv, std::vector<TimedSignal>{});
  return run_process(argv, std::vector<TimedSignal>{{signal_after_s, SIGINT}});
}

}  // namespace insd::test
