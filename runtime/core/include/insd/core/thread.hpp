// The runtime's threads (estimator, sources, sinks), created with a bounded stack.
//
// Why not std::thread: it cannot set a stack size, so every thread gets glibc's default, which is
// RLIMIT_STACK (8 MB on Debian). Under mlockall(MCL_FUTURE) a new mapping is locked and made
// resident whole, so each such thread cost 8 MB of RAM and of RLIMIT_MEMLOCK on a 512 MB board
// for a few tens of kB it ever touches. Threads here take an explicit size instead
// (pthread_attr_setstacksize); use_bounded_default_stacks() applies a bound to the threads that
// libraries create themselves (Cyclone DDS, spdlog) too.
#pragma once

#include <pthread.h>

#include <cstddef>
#include <functional>

namespace insd::core {

// What the runtime's threads get. The estimator's is larger: it touches kEstimatorPrefaultBytes
// of its stack up front (prefault_stack) so that none of its pages faults mid-cycle.
inline constexpr std::size_t kWorkerStackBytes = 512 * 1024;     // a source or a sink thread
inline constexpr std::size_t kEstimatorStackBytes = 1024 * 1024;  // the real-time thread
inline constexpr std::size_t kEstimatorPrefaultBytes = 256 * 1024;
// Threads that libraries start without a size of their own (Cyclone DDS's receive, timed-event,
// delivery and gc threads): they touch 8-24 kB each on the default run.
inline constexpr std::size_t kLibraryStackBytes = 256 * 1024;
static_assert(kEstimatorPrefaultBytes * 2 <= kEstimatorStackBytes, "room beyond the prefaulted part");

// A joinable thread, like std::thread (join, detach; destroying a joinable one terminates).
class Thread {
 public:
  Thread() = default;
  Thread(Thread&& other) noexcept : id_(other.id_), joinable_(other.joinable_) { other.joinable_ = false; }
  Thread& operator=(Thread&& other) noexcept;
  Thread(const Thread&) = delete;
  Thread& operator=(const Thread&) = delete;
  ~Thread();

  bool joinable() const { return joinable_; }
  void join();
  void detach();

 private:
  friend Thread start_thread(std::size_t stack_bytes, std::function<void()> body);
  pthread_t id_{};
  bool joinable_ = false;
};

// ThreadSanitizer carves its static TLS (about 800 kB) out of every thread's stack: its builds
// give each thread this much more, or the estimator's prefaulted 256 kB would overflow.
inline constexpr std::size_t kSanitizerTlsBytes = 1024 * 1024;

// What a thread asked to have `stack_bytes` gets: whole pages, at least PTHREAD_STACK_MIN, plus
// kSanitizerTlsBytes under ThreadSanitizer.
std::size_t granted_stack_bytes(std::size_t stack_bytes);

// Runs `body` on a new thread with a stack of granted_stack_bytes(stack_bytes). Throws
// std::system_error when the thread cannot be created.
Thread start_thread(std::size_t stack_bytes, std::function<void()> body);

// Sets the stack size of threads created later without one of their own (pthread_create with
// default attributes, std::thread: a library's threads) to `stack_bytes`, when that is smaller
// than the default they would get. Returns the default in effect afterwards.
std::size_t use_bounded_default_stacks(std::size_t stack_bytes);

// The stack size of the calling thread, read back from the kernel's view (pthread_getattr_np).
std::size_t current_thread_stack_bytes();

}  // namespace insd::core
