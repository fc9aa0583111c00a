// spsc_ring.hpp: a wait-free single-producer single-consumer ring of trivially copyable T.
#pragma once

#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <type_traits>

namespace spmscan::rt {

/// A bounded FIFO between exactly one producer thread and one consumer thread. The storage is
/// allocated in the constructor and never again; every other member is wait-free (a bounded
/// number of steps, no locks, no system calls), so either side may be an RT thread. The
/// indices are free-running 64-bit counters (they never wrap in practice), each on its own cache
/// line next to the side's cached copy of the other index, so that the sides share a line only
/// when one has to refresh its view of the other.
template <class T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>, "SpscRing holds trivially copyable values");
  static_assert(std::is_default_constructible_v<T>, "SpscRing preallocates default T values");

 public:
  /// A ring that holds up to `capacity` elements (≥ 1); allocates its storage here.
  explicit SpscRing(std::size_t capacity)
      : capacity_(capacity < 1 ? 1 : capacity),
        mask_(std::bit_ceil(capacity_) - 1),
        slots_(std::make_unique<T[]>(mask_ + 1)) {}
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Most elements the ring holds.
  std::size_t capacity() const noexcept { return capacity_; }

  /// Producer: appends v; false (nothing changed) when the ring is full.
  bool try_push(const T& v) noexcept {
    return try_emplace_n(1, [&v](std::size_t) -> const T& { return v; });
  }

  /// Producer: appends all of items or, when they do not all fit, none (returns false).
  bool try_push_n(std::span<const T> items) noexcept {
    return try_emplace_n(items.size(), [items](std::size_t i) -> const T& { return items[i]; });
  }

  /// Producer: appends make(0) … make(n − 1) — all n or, when they do not fit, none (false,
  /// make is not called). The consumer sees them only once all n are written. make must not
  /// throw.
  template <class Make>
  bool try_emplace_n(std::size_t n, Make&& make) noexcept {
    const std::uint64_t tail = prod_.tail.load(std::memory_order_relaxed);
    if (tail + n - prod_.head_cache > capacity_) {
      prod_.head_cache = cons_.head.load(std::memory_order_acquire);
      if (tail + n - prod_.head_cache > capacity_) return false;
    }
    for (std::size_t i = 0; i < n; ++i)
      slots_[(tail + i) & mask_] = make(i);
    prod_.tail.store(tail + n, std::memory_order_release);
    return true;
  }

  /// Producer: room for this many more elements (exact for the producer: it only grows).
  std::size_t free_space() noexcept {
    prod_.head_cache = cons_.head.load(std::memory_order_acquire);
    return capacity_ -
           static_cast<std::size_t>(prod_.tail.load(std::memory_order_relaxed) - prod_.head_cache);
  }

  /// Consumer: removes the oldest element into out; false (out untouched) when empty.
  bool try_pop(T& out) noexcept { return pop_n(std::span<T>(&out, 1)) == 1; }

  /// Consumer: removes up to out.size() of the oldest elements into out; returns the count.
  std::size_t pop_n(std::span<T> out) noexcept {
    const std::uint64_t head = cons_.head.load(std::memory_order_relaxed);
    if (cons_.tail_cache - head < out.size())
      cons_.tail_cache = prod_.tail.load(std::memory_order_acquire);
    const std::size_t avail = static_cast<std::size_t>(cons_.tail_cache - head);
    const std::size_t n = avail < out.size() ? avail : out.size();
    for (std::size_t i = 0; i < n; ++i)
      out[i] = slots_[(head + i) & mask_];
    cons_.head.store(head + n, std::memory_order_release);
    return n;
  }

  /// Elements held, as seen now from any thread: an estimate while either side is active.
  std::size_t size() const noexcept {
    const std::uint64_t head = cons_.head.load(std::memory_order_acquire);
    const std::uint64_t tail = prod_.tail.load(std::memory_order_acquire);
    return tail > head ? static_cast<std::size_t>(tail - head) : 0;
  }

  /// True when size() is 0 (the same estimate).
  bool empty() const noexcept { return size() == 0; }

 private:
  static constexpr std::size_t kCacheLine = 64;  // x86-64 and most ARM cores
  struct alignas(kCacheLine) Producer {
    std::atomic<std::uint64_t> tail{0};  // next slot to write; published with release
    std::uint64_t head_cache = 0;        // the consumer's head as last seen
  };
  struct alignas(kCacheLine) Consumer {
    std::atomic<std::uint64_t> head{0};  // next slot to read; published with release
    std::uint64_t tail_cache = 0;        // the producer's tail as last seen
  };

  const std::size_t capacity_;
  const std::uint64_t mask_;  // storage is the next power of two, so a slot is index & mask
  const std::unique_ptr<T[]> slots_;
  Producer prod_;
  Consumer cons_;
};

}  // namespace spmscan::rt
