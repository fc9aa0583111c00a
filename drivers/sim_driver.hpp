// sim_driver.hpp: the "sim" driver — X and Y drive two simulated piezo axes, stepped in write().
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/emulated_dac.hpp"
#include "drivers/io_queue.hpp"
#include "rt/seqlock.hpp"
#include "sim/piezo.hpp"

namespace spmscan {

/// The CI backend: the X and Y drive of every written block steps a SimPiezo axis (lib/sim,
/// a physically different model from the compensator's) in the RT thread — step_block never
/// allocates — and Z is recorded but not simulated. Both axes are reset demagnetized at 0 V
/// in activate(), or at rest at the outputs of assume_outputs(). The simulation's time is the
/// sample count: an underrun gap is not simulated. Paced by the emulated FIFO like the null driver.
/// Options besides the shared ones: "record_path" (binary record file of every sample with its true
/// displacement; empty, the default, records nothing), "queue_samples" (as the file driver), and
/// "piezo":
/// {"creep": false, "drift": false, "mechanics": true, "play": {"thresholds_V": [],
/// "weights_nm_per_V": []}, "relays": {"up_V": [], "down_V": [], "weights_nm": []}} — the
/// sim's Preisach defaults (±300 V → ±955 nm) are kept and the play and relay banks, empty
/// unless given, add to them: a play bank of a few nm/V makes a backlash-dominated scanner.
class SimDriver final : public EmulatedDac {
 public:
  SimDriver();  ///< unconfigured

  /// The next activate() starts both axes at rest at these X and Y volts (on the branch from
  /// 0 V, settled) instead of demagnetized at 0 V; once, then back to 0 V.
  void assume_outputs(const std::array<double, kChannels>& volts) override;
  /// Latest true displacement of the X and Y axes (any thread; RT-safe).
  bool true_position(double* x_nm, double* y_nm) const noexcept override;
  /// The configuration both axes were built with (tests rebuild an axis from it).
  const PiezoConfig& piezo_config() const { return piezo_; }

 private:
  struct Position {
    double x_nm = 0.0, y_nm = 0.0;
  };

  driver_options::Check configure_device(const nlohmann::json& options,
                                         const driver_options::OutputOptions& shared,
                                         double sample_rate_hz) override;
  DriverCode open(std::string* error) override;
  DriverCode output(const OutputBlock& block, std::size_t n) noexcept override;
  DriverCode close(std::string* error) override;
  std::string device_error() const override;

  PiezoConfig piezo_{};
  std::optional<SimPiezo> x_, y_;
  std::array<double, kChannels> assumed_{};  // where activate() starts the axes
  std::vector<double> true_x_, true_y_;      // one FIFO's worth: the largest block write() takes
  std::string record_path_;
  std::unique_ptr<IoQueue> queue_;  // null when nothing is recorded
  rt::Seqlock<Position> position_;
};

}  // namespace spmscan
