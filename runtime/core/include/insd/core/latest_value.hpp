// LatestValue<T>: one writer thread publishes a value, one reader thread takes the newest.
//
// A seqlock: the writer bumps the sequence to odd, writes, bumps it to even; a reader copies and
// retries when the sequence was odd or moved under it. The writer never waits (it is the
// real-time estimator thread), the reader may retry, and an old value is simply overwritten: the
// reader wants the latest state, not every one. The payload lives in relaxed atomic words, so the
// concurrent copy is not a data race (ThreadSanitizer-clean) and nothing is ever allocated.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <thread>
#include <type_traits>

namespace insd::core {

template <class T>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "copied word by word");
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;

 public:
  // Writer thread only. Wait-free.
  void store(const T& value) noexcept {
    std::uint64_t buf[kWords] = {};
    std::memcpy(buf, &value, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    // Each word is a release store: a reader that acquires a new word also sees the odd sequence
    // stored before it, so its second sequence read detects the overlap. (No fences: GCC's
    // ThreadSanitizer does not model atomic_thread_fence.) On x86 and AArch64 these are plain or
    // stlr stores, cheap on the real-time thread.
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(buf[i], std::memory_order_release);
    seq_.store(s + 2, std::memory_order_release);
  }

  // Reader thread. False when nothing was stored yet; `version` grows with every store.
  bool load(T& out, std::uint64_t& version) const {
    for (;;) {
      const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
      if (s1 & 1u) {
        std::this_thread::yield();
        continue;
      }
      std::uint64_t buf[kWords];
      for (std::size_t i = 0; i < kWords; ++i) buf[i] = words_[i].load(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) != s1) continue;  // ordered after the acquires
      if (s1 == 0) return false;
      std::memcpy(&out, buf, sizeof(T));
      version = s1 / 2;
      return true;
    }
  }

 private:
  std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace insd::core
