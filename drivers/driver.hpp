// driver.hpp: the DAC driver interface — configure → activate → write(block) → deactivate.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "model/result.hpp"
#include "scan/raster.hpp"

namespace spmscan {

/// The analog output channels every driver serves, in this order.
enum class Channel : std::uint8_t { kX = 0, kY = 1, kZ = 2 };
inline constexpr int kChannels = 3;  ///< X, Y and the Z plane/tilt term

/// Typed outcome of a driver call. Every code has a fixed text (driver_code_text) so that the
/// RT thread can report it without allocating.
enum class DriverCode : std::uint8_t {
  kOk,           ///< done
  kNotActive,    ///< write() before activate() or after deactivate()
  kQueueFull,    ///< the I/O thread's bounded queue had no room: the block was dropped
  kUnderrun,     ///< the device (or its emulated FIFO) ran dry before this block arrived
  kDeviceError,  ///< the device or file failed (see the driver's last_error())
  kRateTooHigh,  ///< the sample rate exceeds the driver's maximum update rate
};

/// Fixed text of a code ("ok", "queue full", …).
const char* driver_code_text(DriverCode c);

/// What one output channel is and where it rests.
struct ChannelInfo {
  double min_V = -10.0;       ///< lowest voltage the device can output
  double max_V = 10.0;        ///< highest voltage the device can output
  double park_V = 0.0;        ///< where the output rests when idle, parked or faulted
  double resolution_V = 0.0;  ///< one code step (LSB) in volts; 0 for a continuous output
};

/// What a configured driver declares.
struct DriverInfo {
  std::string name;                               ///< registry name ("sim", "null", "file", …)
  std::array<ChannelInfo, kChannels> channels{};  ///< X, Y, Z
  double max_update_rate_hz = 1e6;                ///< highest sample rate the device accepts
  /// Samples the device holds ahead of its output (its FIFO, or the emulated one of a
  /// software driver): the engine keeps at most this many samples in flight.
  std::uint32_t fifo_samples = 0;
  bool has_true_position = false;  ///< true_position() reports a measured/simulated position
};

/// One block of output, handed to write() by the engine. All spans have the same length.
struct OutputBlock {
  std::uint64_t first_sample = 0;                          ///< engine sample index of element 0
  double sample_rate_hz = 0.0;                             ///< samples per second
  std::array<std::span<const double>, kChannels> volts{};  ///< drive per channel (V)
  std::span<const double> target_x_nm;  ///< intended X axis target per sample (metadata)
  std::span<const double> target_y_nm;  ///< intended Y axis target per sample (metadata)
  std::span<const RasterTag> tags;      ///< line, pixel and flags per sample
  bool amplifier_enable = false;        ///< the amplifier-enable output for this block
};

/// A DAC driver. configure/activate/deactivate run in a non-RT thread and may allocate and
/// block; write() runs in the RT thread and must never allocate, lock, block or throw — a
/// driver whose device can block hands blocks to its own I/O thread through a bounded queue
/// (drivers/io_queue.hpp) and returns kQueueFull when that is full.
class Driver {
 public:
  virtual ~Driver() = default;

  /// Reads the driver's own options (the config's "driver.options" object) at the given
  /// sample rate; the error names the field by its JSON path under "driver.options".
  virtual Result<DriverInfo> configure(const nlohmann::json& options, double sample_rate_hz) = 0;
  /// Before activate(): the outputs are at `volts` (X, Y, Z), not at park — the previous run's
  /// last outputs from the engine's output page. The engine starts from them and ramps to park,
  /// so the driver must not jump them to park in activate(): a real DAC keeps outputting what
  /// it holds; the sim starts its piezo there. The default does nothing (the null and file
  /// drivers have no physical output). Non-RT. (A driver that can read back its outputs
  /// reports them to the engine instead: see drivers/README.md.)
  virtual void assume_outputs(const std::array<double, kChannels>& volts) { (void)volts; }
  /// Opens the device, drives every channel to its park value (or holds the assumed outputs)
  /// and starts accepting write().
  virtual DriverCode activate() = 0;
  /// Outputs one block (RT thread, non-blocking).
  virtual DriverCode write(const OutputBlock& block) noexcept = 0;
  /// Samples the device has accepted but not yet output (emulated from the clock by software
  /// drivers); the engine uses it to keep its lead. RT-safe.
  virtual std::uint32_t queued_samples() const noexcept = 0;
  /// The latest measured (or simulated true) position, nm; false when the driver has none.
  virtual bool true_position(double* x_nm, double* y_nm) const noexcept = 0;
  /// Drives every channel to park, drains queues, closes the device.
  virtual DriverCode deactivate() = 0;
  /// Text of the last kDeviceError (non-RT).
  virtual std::string last_error() const = 0;
};

/// Creates a driver by its registry name ("sim", "null", "file"); nullptr for an unknown name.
std::unique_ptr<Driver> make_driver(const std::string& name);
/// The registered names, comma-separated, for error messages ("file, null, sim").
std::string driver_names();

}  // namespace spmscan
