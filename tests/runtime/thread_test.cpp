// The runtime's threads get the stack they are given (thread.hpp), and library threads started
// afterwards get the bounded default: under mlockall each stack is resident whole.
#include "insd/core/thread.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <thread>

using namespace insd::core;

namespace {
std::size_t page() { return static_cast<std::size_t>(sysconf(_SC_PAGESIZE)); }
}  // namespace

// First in this binary, and the sizes below grow test by test: glibc reuses the stack of a
// finished thread for a new one that asks for up to 4 times less, so a stack read back is exact
// only while no larger one is cached. This one also changes the process-wide default, which the
// threads of the later tests (sized explicitly) ignore.
TEST(Thread, LibraryThreadsGetTheBoundedDefault) {
  const std::size_t now = use_bounded_default_stacks(kLibraryStackBytes);
  EXPECT_EQ(now, kLibraryStackBytes);
  std::size_t seen = 0;
  std::thread t([&] { seen = current_thread_stack_bytes(); });  // as a library would start one
  t.join();
  EXPECT_EQ(seen, kLibraryStackBytes);
  // A larger bound never raises the default.
  EXPECT_EQ(use_bounded_default_stacks(8 * kLibraryStackBytes), kLibraryStackBytes);
}

TEST(Thread, RunsItsBodyWithTheStackItWasGiven) {
  std::size_t seen = 0;
  Thread t = start_thread(kWorkerStackBytes, [&] { seen = current_thread_stack_bytes(); });
  ASSERT_TRUE(t.joinable());
  t.join();
  EXPECT_FALSE(t.joinable());
  EXPECT_EQ(seen, kWorkerStackBytes);
}

TEST(Thread, RoundsAnOddSizeUpToWholePages) {
  std::size_t seen = 0;
  constexpr std::size_t kOdd = kWorkerStackBytes + 100 * 1024 + 1;  // larger than any before
  Thread t = start_thread(kOdd, [&] { seen = current_thread_stack_bytes(); });
  t.join();
  EXPECT_EQ(seen % page(), 0u);
  EXPECT_GE(seen, kOdd);
  EXPECT_LT(seen, kOdd + page());
}

TEST(Thread, ADetachedThreadStillRunsToTheEnd) {
  std::atomic<bool> done{false};
  Thread t = start_thread(kWorkerStackBytes, [&] { done.store(true); });
  t.detach();
  EXPECT_FALSE(t.joinable());
  while (!done.load()) std::this_thread::yield();
}

TEST(Thread, MovingHandsOverTheThread) {
  Thread a = start_thread(kWorkerStackBytes, [] {});
  Thread b = std::move(a);
  EXPECT_FALSE(a.joinable());  // NOLINT(bugprone-use-after-move): what a move leaves is defined here
  ASSERT_TRUE(b.joinable());
  b.join();
}
