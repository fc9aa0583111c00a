// driver.hpp: the driver interface — configure → activate (read_back) → write(block),
// read_inputs, poll_fault → deactivate, with typed results (drivers/README.md, "Writing a driver").
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "drivers/driver_fault.hpp"
#include "model/result.hpp"
#include "scan/raster.hpp"

namespace spmscan {

inline constexpr int kMaxInputs = 8;  ///< input channels a driver may declare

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

/// What one input channel (read once per output sample) measures.
struct InputInfo {
  std::string name;  ///< "sensor_x", "height", "current", "adc0", …
  std::string unit;  ///< "nm", "V", "A", …
};

/// What a configured driver declares.
struct DriverInfo {
  std::string name;                               ///< registry name ("sim", "null", "file", …)
  std::array<ChannelInfo, kChannels> channels{};  ///< X, Y, Z
  double max_update_rate_hz = 1e6;                ///< highest sample rate the device accepts
  /// Samples the device holds ahead of its output (its FIFO, or the emulated one of a
  /// software driver): the engine keeps at most this many samples in flight.
  std::uint32_t fifo_samples = 0;
  /// A displacement sensor: sensor_position() reports what it measures (noise, finite
  /// bandwidth, offset), and the inputs sensor_input_x/y carry it per sample. What a real
  /// instrument has, and what calibration reads.
  bool has_position_sensor = false;
  int sensor_input_x = -1, sensor_input_y = -1;  ///< indices into `inputs`, −1 for none
  /// true_position() reports the simulation's TRUE displacement: the sim's truth, for tests
  /// and benches only — never what a controller or calibration may read.
  bool has_true_position = false;
  /// Input channels (at most kMaxInputs), one value each per output sample (read_inputs()).
  std::vector<InputInfo> inputs;
  /// At most this many samples after output sample k was output, the input row tagged k is
  /// readable (the ADC's conversion and transfer delay). The tag already undoes the delay:
  /// a row tagged k describes the quantity while output sample k was output.
  std::uint32_t input_latency_samples = 0;
  bool can_read_back = false;  ///< read_back() reports what the outputs really are
};

/// Caller-provided storage for read_inputs(): rows of one tag and inputs.size() values.
struct InputRows {
  std::span<std::uint64_t> sample;  ///< the output sample index each row belongs to
  std::span<double> values;         ///< row-major: row r, input k at [r * inputs.size() + k]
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

/// A DAC driver. configure/assume_outputs/activate/read_back/deactivate run in a non-RT thread
/// and may allocate and block; write(), queued_samples(), read_inputs(), poll_fault() and
/// sensor_position() run in the RT thread and must never allocate, lock, block or throw — a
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
  /// After activate(), before the first write(): what the outputs (X, Y, Z) really are, read
  /// from the device; false when it cannot say (DriverInfo::can_read_back false). The engine
  /// starts from these values and ramps them to park — they override the output page's.
  /// Non-RT; may block.
  virtual bool read_back(std::array<double, kChannels>* volts) {
    (void)volts;
    return false;
  }
  /// Outputs one block (RT thread, non-blocking).
  virtual DriverCode write(const OutputBlock& block) noexcept = 0;
  /// Samples the device has accepted but not yet output (emulated from the clock by software
  /// drivers); the engine uses it to keep its lead. RT-safe.
  virtual std::uint32_t queued_samples() const noexcept = 0;
  /// Moves the input rows readable now, oldest first, into `into` (as many as fit); returns
  /// the rows moved. Each row is tagged with its output sample index. RT-safe; the engine
  /// calls it after every write(). The default: no inputs.
  virtual std::size_t read_inputs(const InputRows& into) noexcept {
    (void)into;
    return 0;
  }
  /// The next fault event, once each; false when none is pending. RT-safe, polled every
  /// period. The default: none.
  virtual bool poll_fault(DriverFault* fault) noexcept {
    (void)fault;
    return false;
  }
  /// The latest displacement-sensor reading, nm; false without a sensor. RT-safe, any thread.
  virtual bool sensor_position(double* x_nm, double* y_nm) const noexcept {
    (void)x_nm;
    (void)y_nm;
    return false;
  }
  /// The simulation's latest TRUE displacement, nm (tests only); false for a real device.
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
