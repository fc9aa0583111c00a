// creep.hpp: creep as a bank of first-order modes (the log law, or modes given), and its inverse.
#pragma once

#include <array>
#include <cstdint>

#include "model/result.hpp"

namespace spmscan {

/// Which law a CreepModel is built from (not the sim's CreepLaw of lib/sim/creep.hpp).
enum class CreepModelLaw : std::uint8_t {
  kLog,    ///< logarithmic: Δy·(1 + γ·log10(1 + τ/t0)), approximated by a mode bank
  kModes,  ///< explicit: Δy·(1 + Σ_k w_k·(1 − e^{−τ/τ_k})), the modes given
};

/// Name of a creep law: "log", "modes".
const char* creep_law_name(CreepModelLaw law);

/// Most modes a bank can hold: two per decade over twelve decades.
inline constexpr int kMaxCreepModes = 24;

/// The bounds of CreepParams (one home: validation, fits and docs use these).
inline constexpr double kCreepGammaMax = 0.2;        ///< γ ≤ this, per decade
inline constexpr double kCreepT0MinS = 1e-4;         ///< t0 ≥ this
inline constexpr double kCreepT0MaxS = 10.0;         ///< t0 ≤ this
inline constexpr double kCreepHorizonMaxS = 1e6;     ///< horizon ≤ this (and ≥ 10·t0)
inline constexpr double kCreepRateMinHz = 1.0;       ///< sample rate ≥ this
inline constexpr double kCreepRateMaxHz = 1e7;       ///< sample rate ≤ this
inline constexpr double kCreepTauMinS = 1e-5;        ///< a mode's τ_k ≥ this
inline constexpr double kCreepTauMaxS = 1e7;         ///< a mode's τ_k ≤ this
inline constexpr double kCreepModeWeightMax = 1.0;   ///< each w_k in 0 … this
inline constexpr double kCreepTotalWeightMax = 2.0;  ///< Σ w_k ≤ this (creep ≤ 2× the step)

/// Parameters of creep. kLog: after a step Δy at t_i the displacement grows as
/// Δy·(1 + γ·log10(1 + (t − t_i)/t0)), superposed over all past steps (a bank of modes two per
/// decade from t0 to the horizon). kModes: Δy·(1 + Σ_k w_k·(1 − e^{−(t − t_i)/τ_k})) with the
/// modes given (e.g. identified by fit_creep); gamma, t0 and horizon are then unused.
struct CreepParams {
  double gamma_per_decade = 0.015;          ///< γ, relative growth per decade of time; 0 … 0.2
  double t0_s = 0.1;                        ///< t0, the time scale of the log law; 1e-4 … 10 s
  double horizon_s = 3600.0;                ///< memory: beyond it creep saturates; 10·t0 … 1e6 s
  double sample_rate_hz = 10000.0;          ///< rate of the samples the model is stepped at
  CreepModelLaw law = CreepModelLaw::kLog;  ///< which law the model is built from
  int modes = 0;                            ///< kModes: how many modes; 1 … kMaxCreepModes
  std::array<double, kMaxCreepModes> tau_s{};   ///< kModes: τ_k, kCreepTauMinS … kCreepTauMaxS
  std::array<double, kMaxCreepModes> weight{};  ///< kModes: w_k ≥ 0, Σ ≤ kCreepTotalWeightMax
};

/// A bank of first-order low-passes f_k of the hysteretic displacement h; the creep is
/// Σ_k g_k·(f_k − h_ref), g_k = w_k (kModes) or γ/2 (kLog: log10(1 + τ/t0) ≈ Σ ½·(1 − e^{−τ/τ_k})
/// with τ_k two per decade from t0 to the horizon). A bounded memory that makes the
/// superposition over past steps a recursion, O(modes) per sample and no history buffer.
/// step(), creep(), compensate() and reset() never allocate or throw.
class CreepModel {
 public:
  /// Validates the parameters (naming the field, e.g. "tau_s[3]") and prepares the modes.
  static Result<CreepModel> make(const CreepParams& p);

  /// Sets every mode to rest at displacement y (no creep pending).
  void reset(double y);

  /// Creep expected now from the history of the hysteretic displacement h: Σ g_k·(f_k − h_ref).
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

  /// The modelled step response minus 1: Σ g_k·(1 − e^{−τ/τ_k}). For kLog, divided by γ
  /// (≈ log10(1 + τ/t0)); for kModes as it is.
  double log_law(double tau_s) const;

  /// The modelled step response minus 1, Σ g_k·(1 − e^{−τ/τ_k}), whatever the law.
  double step_creep(double tau_s) const;

  int modes() const { return modes_; }           ///< how many modes the bank holds
  CreepModelLaw law() const { return law_; }     ///< the law it was built from
  double tau(int k) const { return tau_[k]; }    ///< τ_k of mode k < modes()
  double gain(int k) const { return gain_[k]; }  ///< g_k of mode k < modes()

 private:
  CreepModel() = default;
  std::array<double, kMaxCreepModes> f_{};      // low-passed displacement per mode
  std::array<double, kMaxCreepModes> decay_{};  // e^{−dt/τ_k}
  std::array<double, kMaxCreepModes> tau_{};    // τ_k
  std::array<double, kMaxCreepModes> gain_{};   // g_k
  double gamma_ = 0.0, h_ref_ = 0.0;
  int modes_ = 0;
  CreepModelLaw law_ = CreepModelLaw::kLog;
};

}  // namespace spmscan
