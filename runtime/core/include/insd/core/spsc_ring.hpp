// Single-producer single-consumer lock-free ring of trivially copyable records.
//
// Invariants:
//   - exactly one producer thread calls try_push(), exactly one consumer thread calls
//     try_pop()/front()/pop(); the counters may be read from anywhere (relaxed).
//   - capacity is a power of two, so an index maps to a slot with a mask; head_ and tail_ count
//     monotonically (64-bit: they never wrap in practice) and size = head - tail.
//   - head_ (written by the producer) and tail_ (written by the consumer) live on their own cache
//     lines so the two threads do not false-share; each side keeps a private copy of the other's
//     index and re-reads the shared one only when the copy says full/empty, which keeps cache-line
//     traffic to about one transfer per batch instead of one per record.
//   - try_push and try_pop are wait-free: a bounded number of steps, no locks, no allocation.
//     When the ring is full the producer's record is refused and counted as dropped (the estimator
//     must never wait for a sink, and a sink must never stall a source).
//   - memory is allocated once, in the constructor.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <stdexcept>
#include <type_traits>

namespace insd::core {

inline constexpr std::size_t kCacheLine = 64;

template <class T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "records cross the ring by copy");

 public:
  explicit SpscRing(std::size_t capacity)
      : capacity_(capacity), mask_(capacity - 1), slots_(new T[capacity]) {
    if (capacity < 2 || (capacity & (capacity - 1)) != 0)
      throw std::invalid_argument("ring capacity must be a power of two >= 2");
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // Producer side. Returns false (and counts a drop) when full.
  bool try_push(const T& value) {
    return try_push_with([&value](T& slot) { slot = value; });
  }

  // Producer side, for a record that fills only part of a slot: `fill(T& slot)` writes it in
  // place (a slot is reused, so whatever fill leaves alone holds an older record). Returns false
  // (and counts a drop) when full, without calling fill.
  template <class Fill>
  bool try_push_with(Fill&& fill) {
    const std::uint64_t head = producer_.head.load(std::memory_order_relaxed);
    if (head - producer_.tail_cache >= capacity_) {
      producer_.tail_cache = consumer_.tail.load(std::memory_order_acquire);
      if (head - producer_.tail_cache >= capacity_) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
    }
    fill(slots_[head & mask_]);
    producer_.head.store(head + 1, std::memory_order_release);
    return true;
  }

  // Producer side: true when a push would succeed now.
  bool has_space() {
    const std::uint64_t head = producer_.head.load(std::memory_order_relaxed);
    if (head - producer_.tail_cache < capacity_) return true;
    producer_.tail_cache = consumer_.tail.load(std::memory_order_acquire);
    return head - producer_.tail_cache < capacity_;
  }

  // Consumer side: the oldest record, or nullptr when empty. Valid until pop().
  const T* front() {
    const std::uint64_t tail = consumer_.tail.load(std::memory_order_relaxed);
    if (tail == consumer_.head_cache) {
      consumer_.head_cache = producer_.head.load(std::memory_order_acquire);
      if (tail == consumer_.head_cache) return nullptr;
    }
    return &slots_[tail & mask_];
  }

  // Consumer side: discards the record front() returned.
  void pop() {
    const std::uint64_t tail = consumer_.tail.load(std::memory_order_relaxed);
    consumer_.tail.store(tail + 1, std::memory_order_release);
  }

  bool try_pop(T& out) {
    const std::uint64_t tail = consumer_.tail.load(std::memory_order_relaxed);
    if (tail == consumer_.head_cache) {
      consumer_.head_cache = producer_.head.load(std::memory_order_acquire);
      if (tail == consumer_.head_cache) return false;
    }
    out = slots_[tail & mask_];
    consumer_.tail.store(tail + 1, std::memory_order_release);
    return true;
  }

  std::size_t capacity() const { return capacity_; }
  // Counters, readable from any thread. pushed = popped + size + (nothing else); dropped apart.
  std::uint64_t pushed() const { return producer_.head.load(std::memory_order_relaxed); }
  std::uint64_t popped() const { return consumer_.tail.load(std::memory_order_relaxed); }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  std::size_t size_approx() const { return static_cast<std::size_t>(pushed() - popped()); }

 private:
  struct alignas(kCacheLine) ProducerSide {
    std::atomic<std::uint64_t> head{0};
    std::uint64_t tail_cache = 0;  // producer's copy of consumer_.tail
  };
  struct alignas(kCacheLine) ConsumerSide {
    std::atomic<std::uint64_t> tail{0};
    std::uint64_t head_cache = 0;  // consumer's copy of producer_.head
  };

  const std::size_t capacity_;
  const std::size_t mask_;
  std::unique_ptr<T[]> slots_;
  ProducerSide producer_;
  ConsumerSide consumer_;
  alignas(kCacheLine) std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace insd::core
