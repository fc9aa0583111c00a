// seqlock.hpp: a wait-free writer, retrying readers — the latest copy of a trivially copyable T.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace spmscan::rt {

/// One writer publishes T; readers copy it out and retry when a write overlapped. The writer
/// never waits (an RT thread can publish every period); a reader spins only while a write is in
/// progress. The value is held as relaxed atomic words, so no access is a data race.
template <class T>
class Seqlock {
  static_assert(std::is_trivially_copyable_v<T>, "Seqlock holds trivially copyable values");

 public:
  Seqlock() { store(T{}); }
  explicit Seqlock(const T& v) { store(v); }  ///< starts holding v
  Seqlock(const Seqlock&) = delete;
  Seqlock& operator=(const Seqlock&) = delete;

  /// Publishes v (single writer; wait-free).
  void store(const T& v) {
    std::array<std::uint64_t, kWords> buf{};
    std::memcpy(buf.data(), &v, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i)
      words_[i].store(buf[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }

  /// Copies the value out if no write overlapped; false (out untouched) when one did.
  bool try_load(T* out) const {
    const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
    if (s1 & 1u) return false;
    std::array<std::uint64_t, kWords> buf;
    for (std::size_t i = 0; i < kWords; ++i)
      buf[i] = words_[i].load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (seq_.load(std::memory_order_relaxed) != s1) return false;
    std::memcpy(static_cast<void*>(out), buf.data(), sizeof(T));
    return true;
  }

  /// The latest value; retries until a copy is consistent (readers only, never the writer).
  T load() const {
    T v;
    while (!try_load(&v)) {
    }
    return v;
  }

  /// Completed writes so far (even while idle): lets a reader see whether anything changed.
  std::uint64_t version() const { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;
  alignas(64) std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

}  // namespace spmscan::rt
