// creep.hpp: logarithmic creep of the piezo as a bounded bank of first-order modes.
#pragma once

#include <array>
#include <string>

#include "model/result.hpp"

namespace spmscan {

/// Parameters of creep: after a step Δh of the hysteretic displacement at t_i the displacement
/// is Δh·(1 + γ·log10((t − t_i)/t0)), superposed over all past steps, for 3·min_time_s ≲ t − t_i
/// ≤ horizon_s; before, the response is bounded (1 − C at t = t_i), after, it saturates.
struct CreepConfig {
  bool enabled = true;              ///< false: the displacement is the hysteretic one, unchanged
  double gamma_per_decade = 0.015;  ///< γ, relative growth per decade of time; 0 … 0.2
  double t0_s = 0.1;                ///< t0, where the step response equals the step; 1e-4 … 100 s
  double min_time_s = 1e-3;         ///< fastest mode; the law holds from ~3× it; ≤ t0_s
  double horizon_s = 1e4;           ///< slowest mode: beyond it creep saturates; 10·t0_s … 1e7 s
  int modes_per_decade = 3;         ///< density of the bank; 1 … 8
};

/// Most modes a bank can hold.
inline constexpr int kMaxSimCreepModes = 96;

/// Checks every field; the error names it as prefix + field (e.g. "creep.t0_s").
Result<CreepConfig> validate(const CreepConfig& c, const std::string& prefix = {});

/// y = (1 − C)·h + Σ_k w_k·z_k, where each z_k follows h through a first-order lag of time
/// constant τ_k spaced evenly in log τ from min_time_s to horizon_s (exact zero-order-hold
/// recursion). Equal weights w_k = γ/modes_per_decade make Σ w_k·(1 − e^{−τ/τ_k}) grow by γ
/// per decade inside the bank (log-spaced exponentials sum to a log with a ripple of ~1e-5);
/// the slow end is reshaped (creep.cpp) so that the law holds up to the horizon to 0.4 %, not
/// only to two decades short of it. C = Σ w_k·(1 − e^{−t0/τ_k}) anchors the step
/// response at 1 at t0. Fixed storage; step() never allocates or throws.
class Creep {
 public:
  /// Validates the parameters and prepares the modes for the sample rate.
  static Result<Creep> make(const CreepConfig& c, double sample_rate_Hz);

  /// At rest at hysteretic displacement h for longer than the horizon: no creep pending.
  void reset(double h);

  /// Advances one sample of hysteretic displacement h; returns the displacement with creep.
  double step(double h);

  /// The step response: 1 + Σ w·(1 − e^{−τ/τ_k}) − C (what a unit step gives τ seconds later).
  double step_response(double tau_s) const;
  /// Ratio of displacement to h after resting at h beyond the horizon: 1 − C + Σ w.
  double static_gain() const { return enabled_ ? 1.0 - anchor_ + total_ : 1.0; }
  int modes() const { return modes_; }  ///< modes in the bank (0 when disabled)

 private:
  Creep() = default;
  std::array<double, kMaxSimCreepModes> z_{};      // lagged displacement per mode
  std::array<double, kMaxSimCreepModes> alpha_{};  // 1 − e^{−dt/τ_k}
  std::array<double, kMaxSimCreepModes> tau_{};    // τ_k
  std::array<double, kMaxSimCreepModes> w_{};      // w_k
  double anchor_ = 0.0, total_ = 0.0;              // C and Σ w_k
  int modes_ = 0;
  bool enabled_ = false;
};

}  // namespace spmscan
