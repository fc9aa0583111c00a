// io_queue.hpp: the bounded record queue and I/O thread behind which a blocking driver hides.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "drivers/driver.hpp"
#include "drivers/record.hpp"
#include "drivers/record_sink.hpp"
#include "rt/spsc_ring.hpp"

namespace spmscan {

/// The RT thread (sole producer) copies each block's samples as Records into a preallocated
/// SPSC ring; the I/O thread (sole consumer) drains it into a blocking RecordSink. The RT side
/// never waits: a block that does not fit is refused whole (kQueueFull) and a sink failure is
/// latched in an atomic that the RT side reads as kDeviceError. The I/O thread polls the ring
/// every poll period, so the producer makes no system call to wake it.
class IoQueue {
 public:
  /// A queue of capacity records, drained in batches of up to batch records (allocates both).
  explicit IoQueue(std::size_t capacity, std::size_t batch = 4096);
  ~IoQueue();  ///< stops (draining) if still running
  IoQueue(const IoQueue&) = delete;
  IoQueue& operator=(const IoQueue&) = delete;

  /// Starts the I/O thread on sink (non-RT); clears a latched error. The queue must be idle.
  void start(std::unique_ptr<RecordSink> sink);
  /// Lets the thread write every record already accepted, closes the sink and joins (non-RT,
  /// blocks); kDeviceError when the sink failed at any point, else kOk. The producer must have
  /// stopped submitting. Idempotent.
  DriverCode stop();

  /// RT side: queues block as records, with true_x_nm/true_y_nm from true_x/true_y when they
  /// are not empty (else NaN). kNotActive before start(), kDeviceError once the sink failed,
  /// kQueueFull (nothing queued) when the block does not fit. Wait-free, no allocation.
  DriverCode try_submit(const OutputBlock& block, std::span<const double> true_x = {},
                        std::span<const double> true_y = {}) noexcept;
  /// RT side: records that would fit now (exact for the producer; only grows meanwhile).
  std::size_t free_space() noexcept { return ring_.free_space(); }

  bool running() const noexcept { return running_.load(std::memory_order_acquire); }  ///< started
  bool stopping() const noexcept {
    return stop_.load(std::memory_order_acquire);
  }  ///< stop() called
  /// True once the sink failed (latched until the next start()).
  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }
  /// Why the sink failed (non-RT); empty when it has not.
  std::string last_error() const;
  std::uint64_t accepted() const noexcept {
    return accepted_.load(std::memory_order_relaxed);
  }  ///< records queued since start
  std::uint64_t refused() const noexcept {
    return refused_.load(std::memory_order_relaxed);
  }  ///< records refused (queue full)
  std::size_t capacity() const noexcept { return ring_.capacity(); }  ///< most records queued

 private:
  void run();
  void latch(const std::string& why);

  rt::SpscRing<Record> ring_;
  std::vector<Record> batch_;  // the I/O thread's drain buffer
  std::unique_ptr<RecordSink> sink_;
  std::thread thread_;
  std::atomic<bool> running_{false}, stop_{false}, failed_{false};
  std::atomic<std::uint64_t> accepted_{0}, refused_{0};
  std::mutex wake_mutex_;  // only the I/O thread and stop() take it, never the RT side
  std::condition_variable wake_;
  mutable std::mutex error_mutex_;  // guards error_ (I/O thread and last_error())
  std::string error_;
};

}  // namespace spmscan
