// creep.hpp: logarithmic creep as a bank of first-order modes, and its feed-forward inverse.
#pragma once

#include <array>

#include "model/result.hpp"

namespace spmscan {

/// Parameters of logarithmic creep: after a step Δy at t_i the displacement grows as
/// Δy·(1 + γ·log10(1 + (t − t_i)/t0)), superposed over all past steps.
struct CreepParams {
  double gamma_per_decade = 0.015;  ///< γ, relative growth per decade of time; 0 … 0.2
  double t0_s = 0.1;                ///< t0, the time scale of the log law; 1e-4 … 10 s
  double horizon_s = 3600.0;        ///< memory: beyond it creep saturates; 10·t0 … 1e6 s
  double sample_rate_hz = 10000.0;  ///< rate of the samples the model is stepped at
};

/// Most modes a bank can hold: two per decade over twelve decades.
inline constexpr int kMaxCreepModes = 24;

/// log10(1 + τ/t0) ≈ Σ_k w·(1 − e^{−τ/τ_k}) with τ_k spaced two per decade from t0 to the
/// horizon: a bounded memory that makes the superposition over past steps a recursion of
/// first-order low-passes, O(modes) per sample and no history buffer.
class CreepModel {
 public:
  /// Validates the parameters (naming the field) and prepares the modes.
  static Result<CreepModel> make(const CreepParams& p);

  /// Sets every mode to rest at displacement y (no creep pending).
  void reset(double y);

  /// Creep expected now from the history of the hysteretic displacement h: γ·Σ w·(f_k − h_ref).
  double creep() const;

  /// Advances one sample with the hysteretic displacement h of this sample.
  void step(double h);

  /// Feed-forward inverse for one sample: the hysteretic displacement to command so that
  /// h + creep = target, then the model is advanced with it. Returns h.
  double compensate(double target) {
    const double h = target - creep();
    step(h);
    return h;
  }

  /// The modelled step response minus 1, over γ: Σ w·(1 − e^{−τ/τ_k}) ≈ log10(1 + τ/t0).
  double log_law(double tau_s) const;

  int modes() const { return modes_; }  ///< how many modes the bank holds

 private:
  CreepModel() = default;
  std::array<double, kMaxCreepModes> f_{};      // low-passed displacement per mode
  std::array<double, kMaxCreepModes> decay_{};  // e^{−dt/τ_k}
  std::array<double, kMaxCreepModes> tau_{};    // τ_k
  double weight_ = 0.5, gamma_ = 0.0, h_ref_ = 0.0;
  int modes_ = 0;
};

}  // namespace spmscan
