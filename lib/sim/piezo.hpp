// piezo.hpp: the simulated piezo scanner axis — drive volts in, true and sensed displacement out.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "model/result.hpp"
#include "sim/creep.hpp"
#include "sim/disturbance.hpp"
#include "sim/mechanics.hpp"
#include "sim/play.hpp"
#include "sim/preisach.hpp"
#include "sim/relay_bank.hpp"
#include "sim/self_heating.hpp"

namespace spmscan {

/// Everything that defines one simulated axis. The defaults are close to the PZT scanner of
/// the 1995 paper, Fig. 4(a): ±300 V → ±955 nm, H_y ≈ 11 %, a Leaf-like major loop (within
/// ⟨δ⟩ ≈ 0.7 % of the published fit a = 32.6 V, m = 3, n = 1), 1 kHz mechanical resonance.
/// The play and relay banks add their own rate-independent hysteresis (empty by default), so
/// that a backlash-dominated scanner can be simulated. Field names in errors are the
/// JSON-style paths "hysteresis.levels", "play.thresholds_V[2]", "creep.t0_s", …
struct PiezoConfig {
  double sample_rate_Hz = 100e3;  ///< rate of step(); 1 … 1e8 Hz
  PreisachConfig hysteresis{};    ///< the rate-independent part: Preisach relays + linear term
  PlayConfig play{};              ///< Prandtl–Ishlinskii play bank, thresholds within ±v_sat_V
  RelayConfig relays{};           ///< discrete non-ideal relays, thresholds within ±v_sat_V
  CreepConfig creep{};            ///< creep of the hysteretic displacement (power law)
  MechanicsConfig mechanics{};    ///< mechanical response (order 0 switches it off)
  DriftConfig drift{};            ///< thermal drift of the true position
  SelfHeatingConfig self_heating{};  ///< hysteresis loss → tube and housing → expansion (off)
  NoiseConfig noise{};               ///< the sensor: noise, bandwidth and offset of its reading
};

/// Checks every field; the error names the first bad one by its path.
Result<PiezoConfig> validate(const PiezoConfig& c);

/// A copy of c whose hysteresis.y_sat_nm, play and relay weights are scaled by one factor so
/// that, at rest and rate-independently (creep at t0, no dynamics), a full cycle of the drive
/// between −v_peak_V and +v_peak_V spans −y_peak_nm … +y_peak_nm (half the peak-to-peak, for
/// asymmetric weights). The output is linear in the weights, so one simulated cycle gives the
/// exact factor.
Result<PiezoConfig> calibrate(const PiezoConfig& c, double v_peak_V, double y_peak_nm);

/// One scanner axis: drive → Preisach hysteresis (+ linear part) + play bank + relay bank →
/// creep → mechanics → + drift + self-heating expansion = true displacement; → low-pass +
/// offset + noise = sensor reading. This is a different physical model from the Lapshin loop
/// the compensator inverts: its minor loops are congruent (Preisach and Prandtl–Ishlinskii
/// alike), not scaled, its creep a power law (the compensator's a logarithm), and its heat
/// comes from the loop it traverses into a two-node network (the compensator's: one node). All
/// memory is allocated in make(); step() and step_block() never allocate and never throw.
class SimPiezo {
 public:
  /// Validates c (the error names the field) and builds the axis at rest after reset(−1).
  static Result<SimPiezo> make(const PiezoConfig& c);

  /// At rest for longer than the creep horizon after the drive went to −v_sat (at = −1), to
  /// +v_sat (at = +1), or through a decaying alternation to 0 V (at = 0, demagnetized); drift
  /// and the noise sequence restart at sample 0. The settled creep makes the true displacement
  /// creep().static_gain() (≈ 1.08) times the hysteretic one, and leaving the rest starts a
  /// logarithmic recovery; at = 0 rests at ≈ 0 nm, so it starts without one.
  void reset(int at = -1);
  /// At rest at `volts`: demagnetized at 0 V (reset(0)), then driven to `volts` and settled
  /// there (creep and mechanics at rest); drift and the noise restart at sample 0. reset_at(0)
  /// is reset(0). For a restart whose outputs were left at `volts`.
  void reset_at(double volts);

  /// One sample of drive (volts, held for the sample period); returns the true displacement.
  double step(double volts);

  /// Steps over volts, writing the true displacement and, when sensor_nm is not empty, the
  /// sensor reading per sample; bit for bit what step() and sensor() give. Processes
  /// min(volts, true_nm[, sensor_nm]) samples and returns that count.
  std::size_t step_block(std::span<const double> volts, std::span<double> true_nm,
                         std::span<double> sensor_nm = {});

  double true_displacement() const { return true_; }  ///< true displacement of the last step, nm
  /// Sensor reading of the last step: the true displacement through the sensor's low-pass,
  /// plus its offset and noise sample, nm.
  double sensor() const;
  /// Displacement of the rate-independent part alone (Preisach + linear + play + relays), nm.
  double hysteretic_displacement() const { return hysteretic_; }
  std::uint64_t samples() const { return samples_; }                     ///< samples since reset
  double time_s() const { return static_cast<double>(samples_) * dt_; }  ///< time since reset
  const Preisach& hysteresis() const { return preisach_; }  ///< the hysteresis operator
  const PlayBank& play() const { return play_; }            ///< the play (backlash) bank
  const RelayBank& relays() const { return relays_; }       ///< the relay bank
  const Creep& creep() const { return creep_; }             ///< the creep bank
  const SelfHeating& heating() const { return heating_; }   ///< the self-heating network
  const PiezoConfig& config() const { return cfg_; }        ///< the configuration as given

 private:
  SimPiezo(const PiezoConfig& c, Preisach p, PlayBank b, RelayBank r, Creep k, Mechanics m,
           SelfHeating h);
  void settle(double volts, double h);
  double noise(std::uint64_t index) const { return sigma_ == 0.0 ? 0.0 : sigma_ * normal_(index); }

  PiezoConfig cfg_;
  Preisach preisach_;
  PlayBank play_;
  RelayBank relays_;
  Creep creep_;
  Mechanics mech_;
  SelfHeating heating_;
  Drift drift_;
  CounterNormal normal_;
  double dt_ = 0.0, sigma_ = 0.0, true_ = 0.0, hysteretic_ = 0.0;
  double lag_ = 1.0, offset_ = 0.0, sensed_ = 0.0;  // sensor low-pass coefficient, offset, state
  std::uint64_t samples_ = 0;
};

}  // namespace spmscan
