// null_driver.hpp: the "null" driver — accepts every block and emulates a DAC FIFO from the clock.
#pragma once

#include <atomic>
#include <cstdint>

#include "drivers/emulated_dac.hpp"

namespace spmscan {

/// Outputs nothing, but paces like a DAC: queued_samples() drains at the sample rate and a
/// late block is reported as kUnderrun (underrun_samples() counts what was lacking). Options:
/// the shared ones (channels, max_update_rate_hz, fifo_samples) and "inject", the fault
/// injection of tests (driver_options::InjectOptions: a failing write, a stalled write).
class NullDriver final : public EmulatedDac {
 public:
  NullDriver();  ///< unconfigured

 private:
  driver_options::Check configure_device(const nlohmann::json& options,
                                         const driver_options::OutputOptions& shared,
                                         double sample_rate_hz) override;
  DriverCode open(std::string* error) override;
  DriverCode output(const OutputBlock& block, std::size_t n) noexcept override;
  DriverCode close(std::string* error) override;
  std::string device_error() const override;

  driver_options::InjectOptions inject_{};
  std::uint64_t writes_ = 0;              // output() calls since open (RT thread only)
  std::atomic<std::uint64_t> failed_{0};  // the write that failed by injection, 0 = none
};

}  // namespace spmscan
