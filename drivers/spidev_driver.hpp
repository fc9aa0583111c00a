// spidev_driver.hpp: the "spidev" driver — the serial DACs' frames on a kernel SPI controller
// (/dev/spidevB.C), one message per sample from the driver's I/O thread.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "drivers/dac_frame.hpp"
#include "drivers/emulated_dac.hpp"
#include "drivers/io_queue.hpp"
#include "drivers/spidev_transfer.hpp"

namespace spmscan {

/// The default max_update_rate_hz: NOT measured — this machine has no SPI controller. One
/// SPI_IOC_MESSAGE per sample costs the kernel's per-message overhead (tens of µs on a small
/// ARM board); measure on the target and set max_update_rate_hz.
inline constexpr double kSpidevDefaultRateHz = 10e3;

/// Options besides the shared ones: "device" (required, e.g. "/dev/spidev0.0"; it must exist
/// at configure), "speed_hz" [1e3, 1e8] (default 1e7), "word_delay_us" [0, 65535] (default 0),
/// "dac" (read_dac_frame, with no LDAC line: "update" "software" (default) or "each"; the
/// AD5791 needs a chip select per axis and is refused), "queue_samples", "pace" (as gpio_dac).
/// The RT side copies blocks into the I/O queue; the I/O thread sends each sample as one
/// SPI_IOC_MESSAGE (build_transfers). An ioctl failure latches kDeviceError with the errno text.
class SpidevDriver final : public EmulatedDac {
 public:
  SpidevDriver();  ///< unconfigured
  void assume_outputs(const std::array<double, kChannels>& volts) override { assumed_ = volts; }

 private:
  driver_options::Check configure_device(const nlohmann::json& options,
                                         const driver_options::OutputOptions& shared,
                                         double sample_rate_hz) override;
  void declare(DriverInfo* info) const override { info->max_update_rate_hz = rate_hz_; }
  DriverCode open(std::string* error) override;
  DriverCode output(const OutputBlock& block, std::size_t n) noexcept override;
  DriverCode close(std::string* error) override;
  std::string device_error() const override;

  std::string device_;
  SpidevSetup setup_{};
  FrameConfig frame_{};
  std::array<double, kChannels> park_V_{};
  std::optional<std::array<double, kChannels>> assumed_;
  double sample_rate_hz_ = 0.0, rate_hz_ = kSpidevDefaultRateHz;
  bool pace_ = true;
  int fd_ = -1;
  std::unique_ptr<IoQueue> queue_;
};

}  // namespace spmscan
