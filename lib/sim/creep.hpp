// creep.hpp: creep of the simulated piezo — a power law (default) or a logarithmic law, each a
// bounded bank of first-order modes.
#pragma once

#include <array>
#include <string>

#include "model/result.hpp"

namespace spmscan {

/// The form of the creep law. The compensator's CreepModel (lib/hce/creep.hpp) is a logarithmic
/// law: the sim's default is another form, so that an identification only approximates it.
enum class CreepLaw {
  kPower,  ///< S(τ) = 1 + K·((τ/t0)^α − 1), K = γ/(α·ln 10)   (sim:C1)
  kLog,    ///< S(τ) = 1 + γ·log10(τ/t0)                        (sim:C2)
};

/// Parameters of creep: after a step Δh of the hysteretic displacement at t_i the displacement
/// is Δh·S(t − t_i), superposed over all past steps, for 3·min_time_s ≲ t − t_i ≲ horizon_s/10
/// (kPower) or ≤ horizon_s (kLog); before, the response is bounded, after, it saturates.
/// γ is in both laws the growth of S per decade of time at τ = t0 (dS/dlog10 τ); under the
/// power law the growth per decade itself grows as (τ/t0)^α: with the defaults 1.37 % per
/// decade at 0.01 s, 1.5 % at 0.1 s, 1.64 % at 1 s, 1.98 % at 100 s (typical PZT: 1 … 2 %).
struct CreepConfig {
  bool enabled = true;              ///< false: the displacement is the hysteretic one, unchanged
  CreepLaw law = CreepLaw::kPower;  ///< the form of S(τ)
  double gamma_per_decade = 0.015;  ///< γ, relative growth per decade at t0; 0 … 0.2
  double exponent = 0.04;           ///< α of the power law (kPower only); 0.02 … 0.5
  double t0_s = 0.1;                ///< t0, where the step response equals the step; 1e-4 … 100 s
  double min_time_s = 1e-3;         ///< fastest mode; the law holds from ~3× it; ≤ t0_s
  double horizon_s = 1e4;           ///< slowest mode: beyond it creep saturates; 10·t0_s … 1e7 s
  int modes_per_decade = 3;         ///< density of the bank; 1 … 8
};

/// Most modes a bank can hold.
inline constexpr int kMaxSimCreepModes = 96;
/// Bounds of the power-law exponent α: below 0.02 the law is a logarithm to 1e-3 of a step over
/// the four decades a scan sees; above 0.5 a decade more than doubles the creep.
inline constexpr double kMinCreepExponent = 0.02, kMaxCreepExponent = 0.5;

/// Checks every field; the error names it as prefix + field (e.g. "creep.t0_s").
Result<CreepConfig> validate(const CreepConfig& c, const std::string& prefix = {});

/// The law's closed form S(τ) of c ((sim:C1) or (sim:C2)), what the bank approximates.
double creep_law(const CreepConfig& c, double tau_s);

/// y = (1 − C)·h + Σ_k w_k·z_k, where each z_k follows h through a first-order lag of time
/// constant τ_k spaced evenly in log τ from min_time_s to horizon_s (exact zero-order-hold
/// recursion z += (1 − e^{−dt/τ_k})·(h − z)). C = Σ w_k·(1 − e^{−t0/τ_k}) anchors the step
/// response at 1 at t0. The weights are the law's relaxation spectrum sampled at τ_k:
/// - kPower: τ^α = α/Γ(1−α)·∫(1 − e^{−τ/s})·s^α d(ln s), so w_k = K·α/Γ(1−α)·(τ_k/t0)^α·Δln τ
///   (a power-law spectrum, growing towards slow modes) (sim:C3); the modes a continued bank
///   would have beyond the horizon are lumped into the slowest one;
/// - kLog: equal weights w_k = γ/modes_per_decade, the slow end reshaped (creep.cpp) so that
///   the law holds to 0.4 % up to the horizon.
/// Fixed storage; step() never allocates or throws.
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
