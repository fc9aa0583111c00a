// emulated_dac.hpp: what the software drivers (null, file, sim) share — options, the emulated
// FIFO, the active state and the checks every write() makes.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "drivers/driver.hpp"
#include "drivers/driver_options.hpp"
#include "drivers/fifo_clock.hpp"

namespace spmscan {

/// A Driver whose "device" is software: its output FIFO is emulated from the clock
/// (FifoClock), so queued_samples() and kUnderrun behave as with a real DAC. write() checks,
/// in order: active (kNotActive), the block's rate (kRateTooHigh), equal span lengths
/// (kDeviceError), room in the FIFO (kQueueFull: the block is dropped); then the derived
/// driver outputs it, and the block is counted in the FIFO — with kUnderrun when the FIFO had
/// run dry. write() and deactivate() must not overlap (the engine deactivates after its RT
/// thread stopped writing).
class EmulatedDac : public Driver {
 public:
  Result<DriverInfo> configure(const nlohmann::json& options, double sample_rate_hz) final;
  DriverCode activate() final;
  DriverCode write(const OutputBlock& block) noexcept final;
  std::uint32_t queued_samples() const noexcept final { return clock_.queued(); }
  bool true_position(double* x_nm, double* y_nm) const noexcept override;
  DriverCode deactivate() final;
  std::string last_error() const final;

  /// Samples the emulated DAC lacked, summed over every underrun since activate().
  std::uint64_t underrun_samples() const noexcept { return clock_.underrun_samples(); }
  /// True between activate() and deactivate().
  bool active() const noexcept { return active_.load(std::memory_order_acquire); }

 protected:
  /// A driver registered as name whose options hold these keys besides the shared ones
  /// (channels, max_update_rate_hz, fifo_samples).
  EmulatedDac(std::string name, std::vector<const char*> own_keys, bool has_true_position);

  /// Reads the driver's own options (already known to be an object of known keys) and, only
  /// when all are valid, takes them; the shared ones are in `shared`.
  virtual driver_options::Check configure_device(const nlohmann::json& options,
                                                 const driver_options::OutputOptions& shared,
                                                 double sample_rate_hz) = 0;
  /// Opens the device (non-RT); kDeviceError with the reason in *error.
  virtual DriverCode open(std::string* error) = 0;
  /// Outputs a checked block of n > 0 samples that fits the FIFO (RT, non-blocking);
  /// anything but kOk means the block was not output.
  virtual DriverCode output(const OutputBlock& block, std::size_t n) noexcept = 0;
  /// Drains and closes the device (non-RT); kDeviceError with the reason in *error.
  virtual DriverCode close(std::string* error) = 0;
  /// The device's latched error text (non-RT), empty when none.
  virtual std::string device_error() const { return {}; }
  /// Adds what the derived driver declares beyond the shared options (inputs, a sensor,
  /// read-back) to the DriverInfo configure() returns; called after configure_device().
  virtual void declare(DriverInfo* info) const { (void)info; }

 private:
  std::string name_;
  std::vector<const char*> keys_;
  bool has_true_position_;
  driver_options::OutputOptions options_{};
  bool configured_ = false;
  std::atomic<bool> active_{false};
  FifoClock clock_;
  std::atomic<const char*> rt_error_{nullptr};  // fixed text set by write(): no allocation
  std::string error_;                           // open/close failures
};

}  // namespace spmscan
