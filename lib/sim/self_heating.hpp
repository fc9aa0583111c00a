// self_heating.hpp: the sim's self-heating — hysteresis loss into a two-node thermal network
// (piezo tube, housing) whose temperatures expand the scanner.
#pragma once

#include <array>
#include <string>

#include "model/result.hpp"

namespace spmscan {

/// Parameters of self-heating. The heat is the hysteresis loss of the loop the sim actually
/// traverses (κ × ∮V dh, see SelfHeating), not the compensator's ThermalModel (one node fed by
/// the commanded drive, lib/scan/thermal.hpp). The defaults are a tube
/// scanner: a 2 g PZT tube (0.8 J/K) coupled to its housing with τ ≈ 30 s, the housing (50 J/K)
/// to ambient with τ ≈ 10 min, κ = 3e-9 J per nm·V (a 10 nF tube at 3.2 nm/V: q = C·y/g);
/// a full-range ±300 V loop at 2 Hz heats the tube by ≈ 0.03 K and the housing by ≈ 0.007 K,
/// which move the axis by a few nm over minutes.
struct SelfHeatingConfig {
  bool enabled = false;          ///< false: no heat, no expansion
  double joule_per_nm_V = 3e-9;  ///< κ: heat per unit of loop area; 0 … 1e-3 J/(nm·V)
  double tube_heat_capacity_J_per_K = 0.8;      ///< C₁; 1e-4 … 1e4 J/K
  double tube_to_housing_W_per_K = 0.027;       ///< G₁₂; 1e-6 … 1e3 W/K
  double housing_heat_capacity_J_per_K = 50.0;  ///< C₂; 1e-4 … 1e6 J/K
  double housing_to_ambient_W_per_K = 0.08;     ///< G₂; 1e-6 … 1e3 W/K
  double tube_nm_per_K = 100.0;    ///< expansion of the axis per kelvin of the tube; ±1e6 nm/K
  double housing_nm_per_K = 50.0;  ///< expansion per kelvin of the housing; ±1e6 nm/K
};

/// Checks every field; the error names it as prefix + field (e.g. "self_heating.tube_nm_per_K").
Result<SelfHeatingConfig> validate(const SelfHeatingConfig& c, const std::string& prefix = {});

/// Per sample k of drive V and hysteretic displacement h, the loss is the trapezoid of the loop
/// integral with its reversible linear part g·V removed (an exact differential, zero over any
/// closed path, removed only to keep the per-sample heat near zero on a reversible sweep):
///   dE_k = κ·((V_k + V_{k−1})/2·(h_k − h_{k−1}) − g·(V_k + V_{k−1})/2·(V_k − V_{k−1}))  (sh:1)
/// so that Σ dE over a closed cycle is κ·∮V dh = κ × the loop area, and dE = 0 for a constant
/// drive. The power P = dE/dt, held over the sample, drives
///   C₁·dT₁/dt = P − G₁₂·(T₁ − T₂),   C₂·dT₂/dt = G₁₂·(T₁ − T₂) − G₂·T₂              (sh:2)
/// (temperatures above ambient), discretized exactly for a zero-order hold:
/// T[k+1] = Φ·T[k] + Γ·P, Φ = e^{A·dt} by Sylvester's formula on A's two real eigenvalues.
/// The expansion added to the true displacement is a₁·T₁ + a₂·T₂                         (sh:3)
/// (tube_nm_per_K, housing_nm_per_K; their signs set the direction per axis). At steady state
/// T₂ = P̄/G₂ and T₁ = P̄·(1/G₁₂ + 1/G₂). step() never allocates or throws.
class SelfHeating {
 public:
  /// Validates c and prepares the network for the sample rate; g is the axis's linear gain, nm/V.
  static Result<SelfHeating> make(const SelfHeatingConfig& c, double sample_rate_Hz,
                                  double gain_nm_per_V);
  /// At ambient temperature, the last sample at (volts, h).
  void reset(double volts, double h);
  /// Advances one sample; returns the expansion at its end, nm.
  double step(double volts, double h);
  double expansion() const { return a1_ * t_[0] + a2_ * t_[1]; }  ///< nm, after the last step
  double tube_K() const { return t_[0]; }                         ///< T₁ above ambient
  double housing_K() const { return t_[1]; }                      ///< T₂ above ambient
  double power_W() const { return power_; }                       ///< P of the last sample
  double energy_J() const { return energy_; }                     ///< Σ dE since reset

 private:
  SelfHeating() = default;
  std::array<double, 4> phi_{};  // Φ row-major
  std::array<double, 2> gam_{};  // Γ
  std::array<double, 2> t_{};    // T₁, T₂
  double kappa_ = 0, gain_ = 0, rate_ = 0, a1_ = 0, a2_ = 0;
  double v_ = 0, h_ = 0, power_ = 0, energy_ = 0;
  bool enabled_ = false;
};

}  // namespace spmscan
