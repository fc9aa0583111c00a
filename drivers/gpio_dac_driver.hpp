// gpio_dac_driver.hpp: the "gpio_dac" driver — serial DACs (AD5791, AD5686, DAC8568 families)
// bit-banged over GPIO lines on the driver's I/O thread, with LDAC, sync outputs and an
// interlock input that raises a fault event.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "drivers/dac_frame.hpp"
#include "drivers/emulated_dac.hpp"
#include "drivers/gpio_options.hpp"
#include "drivers/io_queue.hpp"

namespace spmscan {

/// The default max_update_rate_hz: the sustained rate of the recording back end measured on
/// this machine (bench/bench_gpio.cpp, `gpio_dac_recording_frames_per_s`: 4.1e4 … 5.4e4
/// frames/s, median of 7 runs of 20000 AD5686 samples — 3 words + LDAC + sync outputs, ≈ 188
/// timed transitions each — over three invocations), rounded down. A real libgpiod line toggle
/// is one ioctl each, far slower; it could not be measured here (no GPIO chip): measure on the
/// target and set max_update_rate_hz.
inline constexpr double kGpioDacDefaultRateHz = 40e3;

/// Options besides the shared ones: read_gpio_options' (backend, chip, lines,
/// interlock_active, recording), "dac" (read_dac_frame), "queue_samples" (the I/O queue, as
/// the file driver) and "pace" (default true: each sample goes out at its time; false: as fast
/// as the lines go, for benches). The RT side only copies blocks into the I/O queue; the I/O
/// thread encodes each sample, clocks its words, pulses LDAC, drives the sync outputs and polls
/// the interlock, whose trip (a falling edge or level, or the recording back end's
/// interlock_at_sample) becomes one DriverFault kInterlock with every channel reachable.
/// activate() writes the start outputs (assume_outputs', else park) and LDAC, then for the
/// AD5791 the control register (offset binary, output on). No read-back (no SDO is wired).
class GpioDacDriver final : public EmulatedDac {
 public:
  GpioDacDriver();  ///< unconfigured

  void assume_outputs(const std::array<double, kChannels>& volts) override;
  bool poll_fault(DriverFault* fault) noexcept override;
  /// The recording back end's lines (after deactivate(), or before activate()); nullptr with
  /// libgpiod.
  const RecordingLines* recording() const;
  /// The wiring and frame configured (tests decode the recording with them).
  const GpioOptions& gpio() const { return gpio_; }
  const FrameConfig& frame() const { return frame_; }

 private:
  driver_options::Check configure_device(const nlohmann::json& options,
                                         const driver_options::OutputOptions& shared,
                                         double sample_rate_hz) override;
  void declare(DriverInfo* info) const override;
  DriverCode open(std::string* error) override;
  DriverCode output(const OutputBlock& block, std::size_t n) noexcept override;
  DriverCode close(std::string* error) override;
  std::string device_error() const override;

  GpioOptions gpio_{};
  FrameConfig frame_{};
  std::array<double, kChannels> park_V_{};
  std::optional<std::array<double, kChannels>> assumed_;
  double sample_rate_hz_ = 0.0, rate_hz_ = kGpioDacDefaultRateHz;
  bool pace_ = true;
  std::unique_ptr<GpioLines> lines_;
  std::unique_ptr<IoQueue> queue_;
  std::atomic<std::uint64_t> fault_{0};  // interlock event: its sample + 1, 0 when none
};

}  // namespace spmscan
