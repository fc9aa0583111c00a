// self_heating.cpp: validation, the exact discretization of the two-node network, and its step.
#include "sim/self_heating.hpp"

#include <cmath>

#include "model/param_check.hpp"

namespace spmscan {

using check::bad;
using check::within;

Result<SelfHeatingConfig> validate(const SelfHeatingConfig& c, const std::string& prefix) {
  struct Bound {
    const char* name;
    double v, lo, hi;
    const char* allowed;
  };
  const Bound bounds[] = {
      {"joule_per_nm_V", c.joule_per_nm_V, 0.0, 1e-3, "0 … 1e-3 J/(nm·V)"},
      {"tube_heat_capacity_J_per_K", c.tube_heat_capacity_J_per_K, 1e-4, 1e4, "1e-4 … 1e4 J/K"},
      {"tube_to_housing_W_per_K", c.tube_to_housing_W_per_K, 1e-6, 1e3, "1e-6 … 1e3 W/K"},
      {"housing_heat_capacity_J_per_K", c.housing_heat_capacity_J_per_K, 1e-4, 1e6,
       "1e-4 … 1e6 J/K"},
      {"housing_to_ambient_W_per_K", c.housing_to_ambient_W_per_K, 1e-6, 1e3, "1e-6 … 1e3 W/K"},
      {"tube_nm_per_K", c.tube_nm_per_K, -1e6, 1e6, "−1e6 … 1e6 nm/K"},
      {"housing_nm_per_K", c.housing_nm_per_K, -1e6, 1e6, "−1e6 … 1e6 nm/K"},
  };
  for (const Bound& b : bounds)
    if (!within(b.v, b.lo, b.hi)) return bad(prefix + b.name, b.v, b.allowed);
  return c;
}

Result<SelfHeating> SelfHeating::make(const SelfHeatingConfig& c, double sample_rate_Hz,
                                      double gain_nm_per_V) {
  if (auto r = validate(c); !r) return r.error();
  SelfHeating s;
  s.enabled_ = c.enabled;
  if (!c.enabled) return s;
  s.kappa_ = c.joule_per_nm_V;
  s.gain_ = gain_nm_per_V;
  s.rate_ = sample_rate_Hz;
  s.a1_ = c.tube_nm_per_K;
  s.a2_ = c.housing_nm_per_K;
  // (sh:2) as dT/dt = A·T + b·P, b = (1/C₁, 0).
  const double c1 = c.tube_heat_capacity_J_per_K, c2 = c.housing_heat_capacity_J_per_K;
  const double g12 = c.tube_to_housing_W_per_K, g2 = c.housing_to_ambient_W_per_K;
  const double a = -g12 / c1, b = g12 / c1, d = g12 / c2, e = -(g12 + g2) / c2;
  // Eigenvalues of [[a, b], [d, e]]: real and distinct (b·d > 0), both negative.
  const double mean = 0.5 * (a + e), root = std::sqrt(0.25 * (a - e) * (a - e) + b * d);
  const double l1 = mean + root, l2 = mean - root, dt = 1.0 / sample_rate_Hz;
  // Φ − I = (expm1(λ₁dt)·(A − λ₂I) − expm1(λ₂dt)·(A − λ₁I))/(λ₁ − λ₂), accurate for dt ≪ τ.
  const double e1 = std::expm1(l1 * dt), e2 = std::expm1(l2 * dt), den = l1 - l2;
  const std::array<double, 4> m{(e1 * (a - l2) - e2 * (a - l1)) / den, (e1 - e2) * b / den,
                                (e1 - e2) * d / den, (e1 * (e - l2) - e2 * (e - l1)) / den};
  s.phi_ = {1.0 + m[0], m[1], m[2], 1.0 + m[3]};
  // Γ = A⁻¹·(Φ − I)·b with b = (1/C₁, 0): A⁻¹ = [[e, −b], [−d, a]]/det.
  const double det = a * e - b * d, x = m[0] / c1, y = m[2] / c1;
  s.gam_ = {(e * x - b * y) / det, (-d * x + a * y) / det};
  return s;
}

void SelfHeating::reset(double volts, double h) {
  t_ = {0.0, 0.0};
  v_ = volts;
  h_ = h;
  power_ = 0.0;
  energy_ = 0.0;
}

double SelfHeating::step(double volts, double h) {
  if (!enabled_) return 0.0;
  const double vm = 0.5 * (volts + v_);
  const double de = kappa_ * (vm * (h - h_) - gain_ * vm * (volts - v_));  // (sh:1)
  v_ = volts;
  h_ = h;
  energy_ += de;
  power_ = de * rate_;
  const double t1 = phi_[0] * t_[0] + phi_[1] * t_[1] + gam_[0] * power_;
  const double t2 = phi_[2] * t_[0] + phi_[3] * t_[1] + gam_[1] * power_;
  t_ = {t1, t2};
  return expansion();  // (sh:3)
}

}  // namespace spmscan
