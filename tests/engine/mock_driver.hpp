// mock_driver.hpp: the engine's test backend — an emulated FIFO that records every block and
// lets a test inject driver codes and a stalled write.
#pragma once

#include <time.h>

#include <atomic>
#include <cstdint>
#include <vector>

#include "drivers/driver.hpp"
#include "drivers/fifo_clock.hpp"

namespace spmscan::engine_test {

/// Records every sample written (into storage preallocated at construction, so that write()
/// allocates nothing) and answers queued_samples() from a FIFO emulated on CLOCK_MONOTONIC.
class MockDriver final : public Driver {
 public:
  /// Room for `capacity` recorded samples; later samples are counted but not recorded.
  explicit MockDriver(std::size_t capacity = 400000, std::uint32_t fifo_samples = 4096)
      : fifo_samples_(fifo_samples) {
    for (auto& v : volts_)
      v.assign(capacity, 0.0);
    tx_.assign(capacity, 0.0);
    ty_.assign(capacity, 0.0);
    enable_.assign(capacity, 0);
    flags_.assign(capacity, 0);
    block_sizes_.assign(capacity / 4 + 16, 0);
  }

  Result<DriverInfo> configure(const nlohmann::json&, double sample_rate_hz) override {
    rate_ = sample_rate_hz;
    clock_.configure(sample_rate_hz, fifo_samples_);
    DriverInfo info;
    info.name = "mock";
    info.fifo_samples = fifo_samples_;
    for (auto& c : info.channels) {
      c.min_V = -1000.0;
      c.max_V = 1000.0;
    }
    return info;
  }
  DriverCode activate() override {
    clock_.start();
    active_.store(true);
    return DriverCode::kOk;
  }
  DriverCode write(const OutputBlock& b) noexcept override {
    if (!active_.load(std::memory_order_relaxed)) return DriverCode::kNotActive;
    const std::int64_t stall = stall_ns_.exchange(0);
    if (stall > 0) {  // a late device: the next wake comes too late
      timespec ts{static_cast<time_t>(stall / 1000000000), static_cast<long>(stall % 1000000000)};
      nanosleep(&ts, nullptr);
    }
    const DriverCode inject = inject_.load(std::memory_order_relaxed);
    if (inject == DriverCode::kQueueFull) return inject;  // dropped, as a full queue does
    const std::size_t n = b.volts[0].size();
    const bool dry = clock_.commit(n, clock_.now());
    std::size_t at = recorded_.load(std::memory_order_relaxed);
    const std::size_t blocks = blocks_.load(std::memory_order_relaxed);
    if (blocks < block_sizes_.size()) block_sizes_[blocks] = static_cast<std::uint32_t>(n);
    for (std::size_t i = 0; i < n && at < tx_.size(); ++i, ++at) {
      for (int c = 0; c < 3; ++c)
        volts_[c][at] = b.volts[c][i];
      tx_[at] = b.target_x_nm[i];
      ty_[at] = b.target_y_nm[i];
      enable_[at] = b.amplifier_enable;
      flags_[at] = b.tags[i].flags;
    }
    recorded_.store(at, std::memory_order_release);
    blocks_.store(blocks + 1, std::memory_order_release);
    return inject == DriverCode::kOk && dry ? DriverCode::kUnderrun : inject;
  }
  std::uint32_t queued_samples() const noexcept override { return clock_.queued(); }
  bool true_position(double*, double*) const noexcept override { return false; }
  DriverCode deactivate() override {
    active_.store(false);
    return DriverCode::kOk;
  }
  std::string last_error() const override { return "injected by the test"; }

  /// Makes every later write() return c (kOk: back to normal).
  void inject(DriverCode c) { inject_.store(c); }
  /// Makes the next write() sleep this long before it returns.
  void stall_next_write(double seconds) {
    stall_ns_.store(static_cast<std::int64_t>(seconds * 1e9));
  }

  std::size_t recorded() const { return recorded_.load(std::memory_order_acquire); }  ///< samples
  std::size_t blocks() const { return blocks_.load(std::memory_order_acquire); }      ///< blocks
  double volts(int c, std::size_t i) const { return volts_[c][i]; }          ///< drive of channel c
  double target_x(std::size_t i) const { return tx_[i]; }                    ///< X target
  double target_y(std::size_t i) const { return ty_[i]; }                    ///< Y target
  bool enable(std::size_t i) const { return enable_[i] != 0; }               ///< amplifier enable
  std::uint16_t flags(std::size_t i) const { return flags_[i]; }             ///< RasterFlag bits
  std::uint32_t block_size(std::size_t k) const { return block_sizes_[k]; }  ///< block k's length
  std::uint64_t underrun_samples() const { return clock_.underrun_samples(); }  ///< FIFO's count

 private:
  std::uint32_t fifo_samples_;
  double rate_ = 0;
  FifoClock clock_;
  std::atomic<bool> active_{false};
  std::atomic<DriverCode> inject_{DriverCode::kOk};
  std::atomic<std::int64_t> stall_ns_{0};
  std::array<std::vector<double>, 3> volts_;
  std::vector<double> tx_, ty_;
  std::vector<std::uint8_t> enable_;
  std::vector<std::uint16_t> flags_;
  std::vector<std::uint32_t> block_sizes_;
  std::atomic<std::size_t> recorded_{0}, blocks_{0};
};

}  // namespace spmscan::engine_test
