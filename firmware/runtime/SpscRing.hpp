// SpscRing.hpp — hands telemetry records from the 1 kHz loop thread to a non-real-time writer thread
// without locks, allocation or system calls (docs/architecture.md §6; docs/realtime-and-can.md §2 item 5).
// OS-free so it sits in auv_app and can be tested on the host; only <atomic> and freestanding-friendly
// headers.
//
// Exactly one producer thread calls tryPush(); exactly one consumer thread calls tryPop(). size(),
// capacity() and dropped() may be called from any thread. A full ring refuses the record (the loop must
// never wait for the writer) and counts the drop.
//
// Indices are free-running std::size_t counters; a slot is counter & (N - 1). Because N is a power of
// two it divides 2^64, so the counters may wrap around std::size_t and the arithmetic stays exact.
// All N slots are usable (full when head - tail == N).
//
// Memory ordering (the whole correctness argument):
// - the producer writes the slot, then stores head with release; the consumer loads head with acquire
//   before reading the slot → the consumer sees the complete record;
// - the consumer reads the slot, then stores tail with release; the producer loads tail with acquire
//   before overwriting the slot → the producer never overwrites a record still being read.
// Each side also keeps a private copy of the other side's index and reloads it only when the copy says
// full/empty, so in steady state each call touches one shared cache line.
//
// Storage is inline (std::array, N * sizeof(T) bytes plus three cache lines): put large rings in static
// storage or inside an object created before the loop starts, not on the loop thread's stack.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <type_traits>

namespace auv::runtime {

// Destructive interference size assumed for x86-64 and Cortex-A (64-byte lines). A constant instead of
// std::hardware_destructive_interference_size, whose value GCC warns may differ between compiler flags.
inline constexpr std::size_t kCacheLineBytes = 64U;  //!< [byte]

template <typename T, std::size_t N>
class SpscRing {
  static_assert(N >= 2U, "SpscRing: capacity must be at least 2");
  static_assert((N & (N - 1U)) == 0U, "SpscRing: capacity must be a power of two");
  static_assert(std::is_trivially_copyable_v<T>,
                "SpscRing: T must be trivially copyable (copied by value, no destructor)");
  static_assert(std::is_default_constructible_v<T>,
                "SpscRing: T must be default constructible (inline storage)");
  static_assert(std::atomic<std::size_t>::is_always_lock_free, "SpscRing: needs lock-free size_t atomics");

 public:
  using value_type = T;

  SpscRing() noexcept = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;
  SpscRing(SpscRing&&) = delete;
  SpscRing& operator=(SpscRing&&) = delete;
  ~SpscRing() = default;

  //! Number of slots. O(1).
  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return N; }

  //! Producer only. Copies `value` into the ring; never blocks, never allocates.
  //! Returns false (and increments dropped()) when the ring is full. O(1): one slot copy, at most
  //! one acquire load of the consumer's index, one release store.
  [[nodiscard]] bool tryPush(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);  // only this thread writes head_
    if (head - tail_cache_ == N) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ == N) {
        // Single writer: a relaxed load + store is exact and avoids a locked read-modify-write.
        dropped_.store(dropped_.load(std::memory_order_relaxed) + 1U, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & kMask] = value;
    head_.store(head + 1U, std::memory_order_release);
    return true;
  }

  //! Consumer only. Moves the oldest record into `out`; returns false (out untouched) when empty.
  //! O(1): one slot copy, at most one acquire load of the producer's index, one release store.
  [[nodiscard]] bool tryPop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);  // only this thread writes tail_
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) {
        return false;
      }
    }
    out = slots_[tail & kMask];
    tail_.store(tail + 1U, std::memory_order_release);
    return true;
  }

  //! Records in the ring, any thread. Approximate while either side is running (a snapshot of two
  //! moving indices); exact when both are quiet. Always in [0, N]. O(1).
  [[nodiscard]] std::size_t size() const noexcept {
    // tail first: head never falls behind a tail value already published, so head - tail cannot go negative.
    const std::size_t tail = tail_.load(std::memory_order_acquire);
    const std::size_t head = head_.load(std::memory_order_acquire);
    const std::size_t used = head - tail;
    return used > N ? N : used;
  }

  //! True when size() == 0 (same caveat as size()). O(1).
  [[nodiscard]] bool empty() const noexcept { return size() == 0U; }

  //! Records refused by tryPush() because the ring was full, since construction. Any thread. O(1).
  [[nodiscard]] std::size_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::size_t kMask = N - 1U;

  // Producer's line: its index, its copy of the consumer's index and the drop counter.
  alignas(kCacheLineBytes) std::atomic<std::size_t> head_{0U};
  std::size_t tail_cache_ = 0U;
  std::atomic<std::size_t> dropped_{0U};

  // Consumer's line.
  alignas(kCacheLineBytes) std::atomic<std::size_t> tail_{0U};
  std::size_t head_cache_ = 0U;

  // Slots start on their own line so the first record does not share a line with tail_.
  alignas(kCacheLineBytes) alignas(T) std::array<T, N> slots_{};
};

}  // namespace auv::runtime
