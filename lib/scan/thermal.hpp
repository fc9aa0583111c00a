// thermal.hpp: the 1995 self-heating estimate — hysteresis loss → temperature → Δl = β·l·ΔT.
#pragma once

#include "model/result.hpp"
#include "scan/window.hpp"

namespace spmscan {

/// Heating power (W) of a hysteresis loop run `cycle_rate_hz` times a second: area × rate ×
/// conversion. The loop's area is in drive-volt·nanometre, which is not an energy (model notes
/// §2); joule_per_v_nm turns it into one (for a piezo it is about the charge per nm of stroke).
double hysteresis_power_w(double loop_area_v_nm, double cycle_rate_hz, double joule_per_v_nm);

/// Thermal parameters of one axis' manipulator: a first-order node to ambient.
struct ThermalAxisConfig {
  double joule_per_v_nm = 0.0;      ///< heat per unit loop area, J/(V·nm); 0 turns heating off
  double resistance_k_per_w = 0.0;  ///< thermal resistance to ambient R (K/W)
  double time_constant_s = 60.0;    ///< time constant τ of the node (s)
  double beta_per_k = 0.0;          ///< thermal expansion coefficient β (1/K), signed
  double length_m = 0.0;            ///< manipulator length l (m)
  int direction = 1;  ///< +1 when expansion moves the tip towards +axis, −1 towards −axis

  // The bounds ThermalModel::make() applies (their one home; the schemas document them).
  static constexpr double kMaxJoulePerVNm = 1e-3;     ///< joule_per_v_nm in 0 … this
  static constexpr double kMaxResistanceKPerW = 1e6;  ///< resistance_k_per_w in 0 … this
  static constexpr double kMinTimeConstantS = 1e-3;   ///< time_constant_s, lowest
  static constexpr double kMaxTimeConstantS = 1e7;    ///< time_constant_s, highest
  static constexpr double kMaxBetaPerK = 1e-3;        ///< |beta_per_k| at most
  static constexpr double kMaxLengthM = 1.0;          ///< length_m in 0 … this
};

/// Thermal parameters of the X and Y manipulators.
struct ThermalConfig {
  double ambient_k = 293.15;  ///< ambient temperature, where the model starts (K)
  static constexpr double kMinAmbientK = 1.0, kMaxAmbientK = 1000.0;  ///< ambient_k's range
  ThermalAxisConfig x{};                                              ///< the X manipulator
  ThermalAxisConfig y{};                                              ///< the Y manipulator
};

/// What heats an axis during a step: its loop's area and how often it is run.
struct LoopHeat {
  double area_v_nm = 0.0;      ///< loop area per cycle (drive V × displacement nm)
  double cycle_rate_hz = 0.0;  ///< cycles per second (fast axis: line rate; slow: frame rate)
};

/// The state of one axis' thermal node.
struct ThermalAxisState {
  double power_w = 0.0;        ///< heating power of the last step (W)
  double delta_k = 0.0;        ///< temperature rise above ambient ΔT (K)
  double temperature_k = 0.0;  ///< the node's temperature, ambient + ΔT (K)
  double expansion_nm = 0.0;  ///< tip displacement by expansion, direction·β·l·ΔT (1995:46), nm
};

/// The self-heating estimate of 1995 §III: P = S·f·k → C·dΔT/dt = P − ΔT/R (τ = R·C) →
/// Δl = β·l·ΔT (1995:46), per axis. Steps are exact for inputs held over the step (exponential
/// discretization), so the result does not depend on how time is split. No allocation.
class ThermalModel {
 public:
  /// Validates a configuration; the error names the offending field (x.… or y.…).
  static Result<ThermalModel> make(const ThermalConfig& c);

  /// Advances by dt_s seconds with each axis' heat held over the step; a negative or NaN power
  /// counts as 0, and a step of dt_s ≤ 0 (or NaN) does nothing.
  void step(const LoopHeat& x, const LoopHeat& y, double dt_s);

  const ThermalAxisState& x() const { return x_; }  ///< the X node
  const ThermalAxisState& y() const { return y_; }  ///< the Y node
  /// The window offset that compensates the expansion, −expansion per axis (nm): the thermal
  /// component of DriftComponents.
  AxisNm offset() const { return {-x_.expansion_nm, -y_.expansion_nm}; }
  const ThermalConfig& config() const { return cfg_; }  ///< the validated configuration

 private:
  ThermalModel() = default;
  ThermalConfig cfg_{};
  ThermalAxisState x_{}, y_{};
};

}  // namespace spmscan
