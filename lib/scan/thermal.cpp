// thermal.cpp: validation and the exact first-order step of the self-heating estimate.
#include "scan/thermal.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "model/param_check.hpp"

namespace spmscan {
namespace {

using check::bad;
using check::within;

constexpr double kNmPerM = 1e9;

Result<ThermalAxisConfig> check_axis(const ThermalAxisConfig& a, const std::string& axis) {
  if (!within(a.joule_per_v_nm, 0.0, ThermalAxisConfig::kMaxJoulePerVNm)) {
    return bad(axis + ".joule_per_v_nm", a.joule_per_v_nm, "0 … 1e-3 J/(V·nm)",
               "about the charge per nm of stroke, C/nm: 1e-9 … 1e-7 for common scanners");
  }
  if (!within(a.resistance_k_per_w, 0.0, ThermalAxisConfig::kMaxResistanceKPerW))
    return bad(axis + ".resistance_k_per_w", a.resistance_k_per_w, "0 … 1e6 K/W");
  if (!within(a.time_constant_s, ThermalAxisConfig::kMinTimeConstantS,
              ThermalAxisConfig::kMaxTimeConstantS))
    return bad(axis + ".time_constant_s", a.time_constant_s, "1e-3 … 1e7 s");
  if (!within(a.beta_per_k, -ThermalAxisConfig::kMaxBetaPerK, ThermalAxisConfig::kMaxBetaPerK)) {
    return bad(axis + ".beta_per_k", a.beta_per_k, "−1e-3 … 1e-3 1/K",
               "expansion coefficients are a few 1e-6 1/K: is this in ppm/K?");
  }
  if (!within(a.length_m, 0.0, ThermalAxisConfig::kMaxLengthM))
    return bad(axis + ".length_m", a.length_m, "0 … 1 m");
  if (a.direction != 1 && a.direction != -1) {
    return ParamError{axis + ".direction", std::to_string(a.direction), "+1 or −1",
                      "the sense in which the manipulator's expansion moves the tip"};
  }
  return a;
}

void step_axis(const ThermalAxisConfig& c, double ambient_k, const LoopHeat& heat, double dt_s,
               ThermalAxisState& s) {
  s.power_w = std::max(0.0, hysteresis_power_w(heat.area_v_nm, heat.cycle_rate_hz,
                                               c.joule_per_v_nm));  // NaN → 0 too
  // Exact solution of τ·dΔT/dt = R·P − ΔT over the step, with P held.
  const double steady = c.resistance_k_per_w * s.power_w;
  const double decay = std::exp(-dt_s / c.time_constant_s);
  s.delta_k = steady + (s.delta_k - steady) * decay;
  s.temperature_k = ambient_k + s.delta_k;
  s.expansion_nm = c.direction * c.beta_per_k * c.length_m * s.delta_k * kNmPerM;
}

}  // namespace

double hysteresis_power_w(double loop_area_v_nm, double cycle_rate_hz, double joule_per_v_nm) {
  return loop_area_v_nm * cycle_rate_hz * joule_per_v_nm;
}

Result<ThermalModel> ThermalModel::make(const ThermalConfig& c) {
  if (!within(c.ambient_k, ThermalConfig::kMinAmbientK, ThermalConfig::kMaxAmbientK))
    return bad("ambient_k", c.ambient_k, "1 … 1000 K", "an absolute temperature, not °C");
  if (auto r = check_axis(c.x, "x"); !r) return r.error();
  if (auto r = check_axis(c.y, "y"); !r) return r.error();
  ThermalModel m;
  m.cfg_ = c;
  m.x_.temperature_k = m.y_.temperature_k = c.ambient_k;
  return m;
}

void ThermalModel::step(const LoopHeat& x, const LoopHeat& y, double dt_s) {
  if (!(dt_s > 0.0)) return;
  step_axis(cfg_.x, cfg_.ambient_k, x, dt_s, x_);
  step_axis(cfg_.y, cfg_.ambient_k, y, dt_s, y_);
}

}  // namespace spmscan
