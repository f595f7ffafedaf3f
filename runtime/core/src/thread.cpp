#include "insd/core/thread.hpp"

#include <unistd.h>

#include <algorithm>
#include <exception>
#include <memory>
#include <system_error>

namespace insd::core {
namespace {

void* thread_entry(void* arg) {
  const std::unique_ptr<std::function<void()>> body(static_cast<std::function<void()>*>(arg));
  (*body)();
  return nullptr;
}

}  // namespace

std::size_t granted_stack_bytes(std::size_t stack_bytes) {
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  std::size_t bytes = std::max<std::size_t>(stack_bytes, PTHREAD_STACK_MIN);
#if defined(__SANITIZE_THREAD__)
  bytes += kSanitizerTlsBytes;
#endif
  return (bytes + page - 1) / page * page;
}

Thread& Thread::operator=(Thread&& other) noexcept {
  if (this != &other) {
    if (joinable_) std::terminate();
    id_ = other.id_;
    joinable_ = other.joinable_;
    other.joinable_ = false;
  }
  return *this;
}

Thread::~Thread() {
  if (joinable_) std::terminate();
}

void Thread::join() {
  if (!joinable_) throw std::system_error(std::make_error_code(std::errc::invalid_argument), "join");
  pthread_join(id_, nullptr);
  joinable_ = false;
}

void Thread::detach() {
  if (!joinable_) throw std::system_error(std::make_error_code(std::errc::invalid_argument), "detach");
  pthread_detach(id_);
  joinable_ = false;
}

Thread start_thread(std::size_t stack_bytes, std::function<void()> body) {
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  int rc = pthread_attr_setstacksize(&attr, granted_stack_bytes(stack_bytes));
  auto owned = std::make_unique<std::function<void()>>(std::move(body));
  Thread t;
  if (rc == 0) rc = pthread_create(&t.id_, &attr, thread_entry, owned.get());
  pthread_attr_destroy(&attr);
  if (rc != 0) throw std::system_error(rc, std::generic_category(), "pthread_create");
  owned.release();  // the thread owns it now
  t.joinable_ = true;
  return t;
}

std::size_t use_bounded_default_stacks(std::size_t stack_bytes) {
  pthread_attr_t attr;
  std::size_t current = 0;
  if (pthread_getattr_default_np(&attr) != 0) return 0;
  pthread_attr_getstacksize(&attr, &current);
#if defined(__SANITIZE_THREAD__)
  // glibc refuses (EINVAL) a thread whose stack cannot hold ThreadSanitizer's static TLS, and
  // TSan enlarges only stacks whose size was given: its builds keep glibc's default.
  stack_bytes = current;
#endif
  const std::size_t wanted = std::min(current, granted_stack_bytes(stack_bytes));
  if (wanted < current && pthread_attr_setstacksize(&attr, wanted) == 0 && pthread_setattr_default_np(&attr) == 0)
    current = wanted;
  pthread_attr_destroy(&attr);
  return current;
}

std::size_t current_thread_stack_bytes() {
  pthread_attr_t attr;
  std::size_t bytes = 0;
  if (pthread_getattr_np(pthread_self(), &attr) != 0) return 0;
  pthread_attr_getstacksize(&attr, &bytes);
  pthread_attr_destroy(&attr);
  return bytes;
}

}  // namespace insd::core
