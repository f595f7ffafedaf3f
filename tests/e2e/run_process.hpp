// Runs the insd binary as a child process for end-to-end tests: captures stdout+stderr, the exit
// code and how long it took; optionally sends a signal after a delay.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace insd::test {

struct ProcessResult {
  int exit_code = -1;
  std::string output;
  double seconds = 0.0;
  double seconds_after_signal = -1.0;
};

inline std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v ? v : fallback;
}

inline std::string insd_binary() { return env_or("INSD_BIN_DIR", "build/release/bin") + "/insd"; }
inline std::string source_dir() { return env_or("INSD_SOURCE_DIR", "."); }

// Runs argv; if signal_after_s >= 0 sends SIGINT then. Output goes through a pipe.
inline ProcessResult run_process(const std::vector<std::string>& argv, double signal_after_s = -1.0) {
  int fds[2];
  ProcessResult r;
  if (pipe(fds) != 0) return r;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  close(fds[1]);
  std::thread killer;
  std::chrono::steady_clock::time_point signalled{};
  if (signal_after_s >= 0) {
    killer = std::thread([&] {
      std::this_thread::sleep_for(std::chrono::duration<double>(signal_after_s));
      signalled = std::chrono::steady_clock::now();
      kill(pid, SIGINT);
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
  if (signal_after_s >= 0) r.seconds_after_signal = std::chrono::duration<double>(t1 - signalled).count();
  return r;
}

}  // namespace insd::test
