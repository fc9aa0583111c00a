// triple_buffer.hpp: a wait-free single-writer, single-reader handoff of the latest value.
#pragma once

#include <atomic>
#include <cstdint>

namespace spmscan::rt {

/// Three slots of T passed between one writer and one reader without either ever waiting: the
/// writer fills its own slot and exchanges it with the shared "back" slot; the reader exchanges
/// its slot with the back one when that holds a value it has not seen. Values, not pointers:
/// the slots live here, so a reader that drops an old value frees nothing (T's copy-assignment
/// runs in the writer's thread only).
template <class T>
class TripleBuffer {
 public:
  /// Every slot starts as a copy of `initial`, which the reader sees until the first publish.
  explicit TripleBuffer(const T& initial) : slots_{initial, initial, initial} {}
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  /// The writer's slot: fill it (copy-assign), then publish(). Writer thread only.
  T& write_slot() { return slots_[write_]; }
  /// Makes the writer's slot the latest value; the writer gets the old back slot. Wait-free.
  void publish() {
    write_ = back_.exchange(static_cast<std::uint8_t>(write_ | kFresh), std::memory_order_acq_rel) &
             kIndex;
  }
  /// Copy-assigns v into the writer's slot and publishes it. Writer thread only.
  void write(const T& v) {
    write_slot() = v;
    publish();
  }

  /// Takes the latest published value if there is one the reader has not seen; true when it
  /// did. Reader thread only; wait-free.
  bool update() {
    if ((back_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    front_ = back_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    return true;
  }
  /// The reader's current value (stable until its next update()). Reader thread only.
  const T& read() const { return slots_[front_]; }
  /// The reader's current value, mutable (the reader owns its slot). Reader thread only.
  T& read_mut() { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  T slots_[3];
  std::uint8_t write_ = 0;  // writer-owned slot
  std::uint8_t front_ = 1;  // reader-owned slot
  alignas(64) std::atomic<std::uint8_t> back_{2};
};

}  // namespace spmscan::rt
