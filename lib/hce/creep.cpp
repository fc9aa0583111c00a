// creep.cpp: the mode bank of the logarithmic creep law and its recursion.
#include "hce/creep.hpp"

#include "model/param_check.hpp"

#include <cmath>
#include <string>

namespace spmscan {
using check::bad;

Result<CreepModel> CreepModel::make(const CreepParams& p) {
  if (!(p.gamma_per_decade >= 0.0 && p.gamma_per_decade <= 0.2)) {
    return bad("gamma_per_decade", p.gamma_per_decade, "0 … 0.2 (typical PZT: 0.01 … 0.02)");
  }
  if (!(p.t0_s >= 1e-4 && p.t0_s <= 10.0)) return bad("t0_s", p.t0_s, "1e-4 … 10 s");
  if (!(p.horizon_s >= 10.0 * p.t0_s && p.horizon_s <= 1e6)) {
    return bad("horizon_s", p.horizon_s, "10·t0_s … 1e6 s");
  }
  if (!(p.sample_rate_hz >= 1.0 && p.sample_rate_hz <= 1e7)) {
    return bad("sample_rate_hz", p.sample_rate_hz, "1 … 1e7 Hz");
  }
  CreepModel c;
  c.gamma_ = p.gamma_per_decade;
  // Two modes per decade, weight 1/2 each: every decade of τ adds one to the sum, as log10 does.
  const double decades = std::log10(p.horizon_s / p.t0_s);
  c.modes_ = std::min(kMaxCreepModes, static_cast<int>(std::ceil(2.0 * decades)) + 1);
  c.weight_ = 0.5;
  const double dt = 1.0 / p.sample_rate_hz;
  for (int k = 0; k < c.modes_; ++k) {
    // τ_k = t0·10^{k/2 + 0.44}: the offset that minimizes the worst deviation from
    // log10(1 + τ/t0) over τ ∈ [t0, 10⁴·t0] (0.07 decades; found by a scan of the offset).
    c.tau_[k] = p.t0_s * std::pow(10.0, 0.5 * k + 0.44);
    c.decay_[k] = std::exp(-dt / c.tau_[k]);
  }
  return c;
}

void CreepModel::reset(double y) {
  f_.fill(y);
  h_ref_ = y;
}

double CreepModel::creep() const {
  double s = 0.0;
  for (int k = 0; k < modes_; ++k)
    s += f_[k] - h_ref_;
  return gamma_ * weight_ * s;
}

void CreepModel::step(double h) {
  for (int k = 0; k < modes_; ++k)
    f_[k] = h + decay_[k] * (f_[k] - h);
}

double CreepModel::log_law(double tau_s) const {
  double s = 0.0;
  for (int k = 0; k < modes_; ++k)
    s += weight_ * (1.0 - std::exp(-tau_s / tau_[k]));
  return s;
}

}  // namespace spmscan
