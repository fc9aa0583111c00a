// modbus_driver.hpp: the "modbus" driver — axis set-points as holding registers of an
// analog-output module or HV amplifier (libmodbus, TCP or RTU), written on its own I/O thread.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "drivers/driver.hpp"
#include "drivers/modbus_config.hpp"
#include "drivers/modbus_link.hpp"
#include "rt/spsc_ring.hpp"

namespace spmscan {

/// What the Modbus link is doing (non-RT; for status, logs and tests).
struct ModbusLinkStatus {
  bool connected = false;
  /// A link loss or an exception reply stopped the set-point writes: nothing more is written
  /// until the next activate(), which reads the registers back so that the engine ramps from
  /// them instead of jumping.
  bool latched = false;
  std::uint64_t losses = 0;      ///< link losses since activate()
  std::uint64_t reconnects = 0;  ///< successful reconnections since activate()
  std::uint64_t attempts = 0;    ///< reconnection attempts since the last loss
  double backoff_s = 0.0;        ///< the wait before the next attempt
  std::uint64_t written = 0;     ///< samples written to the module since activate()
  std::uint64_t late = 0;  ///< samples that came late after the queue ran dry (pacing restarted)
  bool has_read_back = false;                 ///< read_back holds the set-point registers as read
  std::array<double, kChannels> read_back{};  ///< at activate(), or at a reconnect
  std::array<int, modbus::kStatusKinds> status_bits{};  ///< the status bits as last read
  std::string last_error;                               ///< the latest failure, with where and why
};

/// Each sample's X, Y, Z set-points (volts → counts, 16 or 32 bit, word order) become one
/// write_registers when the channels' registers are contiguous, else one per channel, written
/// by the driver's I/O thread paced at the engine's sample rate (≤ update_rate_hz, declared as
/// max_update_rate_hz). write() only copies the block into a bounded SPSC ring (kQueueFull when
/// it does not fit). A link loss latches a kLinkLost fault event with no channel reachable (the
/// module's comms watchdog holds its safe value, declared as park_V), then the I/O thread
/// reconnects with bounded exponential backoff and reads the set-points back (read_back()).
/// An exception reply latches a kDeviceFault event; last_error() gives its code and meaning.
/// Status bits (amplifier enable, over temperature, comms watchdog) raise fault events.
/// Options: drivers/README.md and docs/drivers.md ("modbus").
class ModbusDriver final : public Driver {
 public:
  ModbusDriver() = default;
  ~ModbusDriver() override;

  Result<DriverInfo> configure(const nlohmann::json& options, double sample_rate_hz) override;
  DriverCode activate() override;
  bool read_back(std::array<double, kChannels>* volts) override;
  DriverCode write(const OutputBlock& block) noexcept override;
  std::uint32_t queued_samples() const noexcept override;
  bool poll_fault(DriverFault* fault) noexcept override;
  bool true_position(double*, double*) const noexcept override { return false; }
  DriverCode deactivate() override;
  std::string last_error() const override;

  ModbusLinkStatus link_status() const;  ///< a copy (non-RT)
  /// The q-quantile (0 … 1) of the last kRttWindow set-point writes' round trips, seconds;
  /// 0 before any write (non-RT).
  double round_trip_quantile(double q) const;
  static constexpr std::size_t kRttWindow = 4096;

 private:
  struct SetPoint {
    std::uint64_t sample = 0;
    std::array<double, kChannels> volts{};
  };

  void run();                          // the I/O thread
  bool reconnect_step();               // one attempt after the backoff; true when connected
  void write_next(const SetPoint& p);  // paced write of one sample
  void poll_status();                  // the status bits; fault events on a new fault
  void fail(const modbus::LinkError& e, std::uint64_t sample);
  void raise(DriverFaultKind kind, std::uint64_t sample) noexcept;
  void discard_queue();

  modbus::Config config_{};
  bool configured_ = false;
  double sample_rate_hz_ = 0.0;
  std::unique_ptr<rt::SpscRing<SetPoint>> ring_;
  std::unique_ptr<modbus::Link> link_;
  std::thread thread_;
  std::atomic<bool> active_{false}, stop_{false};
  std::atomic<std::uint64_t> accepted_{0}, done_{0};  // samples queued / written or discarded
  std::atomic<std::uint32_t> pending_{0};             // fault kinds raised, not yet polled
  std::atomic<std::uint64_t> fault_sample_{0};
  std::atomic<const char*> rt_error_{nullptr};
  std::int64_t t0_ns_ = 0;  // pacing: sample k0 is due at t0 (I/O thread only)
  std::uint64_t k0_ = 0;
  bool paced_ = false;
  bool dry_ = true;  // the ring was found empty since the last sample written
  std::int64_t next_status_ns_ = 0, next_attempt_ns_ = 0;
  mutable std::mutex status_mutex_;  // never taken by the RT thread
  ModbusLinkStatus status_;
  std::vector<float> rtt_s_;  // ring of round trips (guarded by status_mutex_)
  std::size_t rtt_count_ = 0;
};

}  // namespace spmscan
