// sim_driver.hpp: the "sim" driver — X and Y drive two simulated piezo axes, stepped in write(),
// read by a displacement sensor; inputs, fault events and read-back as a real device has them.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/emulated_dac.hpp"
#include "drivers/fault_inject.hpp"
#include "drivers/input_ring.hpp"
#include "drivers/io_queue.hpp"
#include "drivers/position_sensor.hpp"
#include "rt/seqlock.hpp"
#include "sim/piezo.hpp"

namespace spmscan {

/// The CI backend: the X and Y drive of every written block steps a SimPiezo axis (lib/sim,
/// a physically different model from the compensator's) in the RT thread — step_block never
/// allocates — and Z is recorded but not simulated. Both axes are reset demagnetized at 0 V
/// in activate(), or at rest at the outputs of assume_outputs(). The simulation's time is the
/// sample count: an underrun gap is not simulated. Paced by the emulated FIFO like the null driver.
/// Every part of the Driver interface:
/// - a displacement sensor per axis (PositionSensor: noise, first-order bandwidth, offset,
///   seeded), read by sensor_position() and as the inputs "sensor_x", "sensor_y" (nm), one row
///   per output sample tagged with its index (input latency 0);
/// - the true displacement (true_position(), tests only);
/// - read_back(): the volts its "DAC" holds (the last sample output, or where activate() put it);
/// - fault events injected at a write ("inject"): the unreachable channels hold their last value.
/// Options besides the shared ones: "record_path" (binary record file of every sample with its
/// true displacement; empty, the default, records nothing), "queue_samples" (as the file
/// driver), "sensor" (SensorOptions), "inject" (FaultInjectOptions) and "piezo":
/// {"creep": false, "drift": false, "mechanics": true, "self_heating": false, "play":
/// {"thresholds_V": [], "weights_nm_per_V": []}, "relays": {"up_V": [], "down_V": [], "weights_nm":
/// []}} — the sim's Preisach defaults (±300 V → ±955 nm) are kept and the play and relay banks,
/// empty unless given, add to them: a play bank of a few nm/V makes a backlash-dominated scanner.
class SimDriver final : public EmulatedDac {
 public:
  SimDriver();  ///< unconfigured

  /// The next activate() starts both axes at rest at these X and Y volts (on the branch from
  /// 0 V, settled) instead of demagnetized at 0 V; once, then back to 0 V.
  void assume_outputs(const std::array<double, kChannels>& volts) override;
  /// The volts the sim holds on X, Y, Z: where activate() started it, then the last sample of
  /// each reachable channel (also after deactivate(): a DAC holds its outputs). Not while
  /// write() runs in another thread.
  bool read_back(std::array<double, kChannels>* volts) override;
  /// The sensor rows of the blocks written since the last call (RT-safe).
  std::size_t read_inputs(const InputRows& into) noexcept override;
  /// The injected fault event, once (RT-safe).
  bool poll_fault(DriverFault* fault) noexcept override;
  /// Latest sensor reading of the X and Y axes (any thread; RT-safe).
  bool sensor_position(double* x_nm, double* y_nm) const noexcept override;
  /// Latest true displacement of the X and Y axes (any thread; RT-safe).
  bool true_position(double* x_nm, double* y_nm) const noexcept override;
  /// The configuration the X axis was built with (tests rebuild an axis from it).
  const PiezoConfig& piezo_config() const { return piezo_; }
  /// The Y axis's: X's but for the self-heating expansion coefficients.
  const PiezoConfig& piezo_config_y() const { return piezo_y_; }
  /// Input rows overwritten before read_inputs() took them.
  std::uint64_t inputs_dropped() const noexcept { return inputs_.dropped(); }

 private:
  struct Position {
    double x_nm = 0.0, y_nm = 0.0;
  };

  driver_options::Check configure_device(const nlohmann::json& options,
                                         const driver_options::OutputOptions& shared,
                                         double sample_rate_hz) override;
  void declare(DriverInfo* info) const override;
  DriverCode open(std::string* error) override;
  DriverCode output(const OutputBlock& block, std::size_t n) noexcept override;
  DriverCode close(std::string* error) override;
  std::string device_error() const override;
  std::span<const double> drive(int c, const OutputBlock& block, std::size_t n) noexcept;
  void sense(std::uint64_t first, std::size_t n) noexcept;

  PiezoConfig piezo_{}, piezo_y_{};
  std::optional<SimPiezo> x_, y_;
  SensorOptions sensor_options_{};
  std::array<PositionSensor, 2> sensor_{};
  FaultInjectOptions inject_{};
  std::array<double, kChannels> assumed_{};  // where activate() starts the axes
  std::array<double, kChannels> held_{};     // what the outputs hold (read_back)
  std::vector<double> true_x_, true_y_;      // one FIFO's worth: the largest block write() takes
  std::array<std::vector<double>, 2> hold_;  // the drive of an unreachable X or Y
  InputRing inputs_;
  std::uint64_t writes_ = 0;              // blocks output since activate (RT thread only)
  ChannelMask reachable_ = kAllChannels;  // RT thread only
  std::optional<DriverFault> fault_;      // pending event (RT thread only)
  std::string record_path_;
  std::unique_ptr<IoQueue> queue_;  // null when nothing is recorded
  rt::Seqlock<Position> position_, sensed_;
};

}  // namespace spmscan
