// creep.cpp: the mode bank of the logarithmic or explicit creep law and its recursion.
#include "hce/creep.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "model/param_check.hpp"

namespace spmscan {
using check::bad;
using check::within;

const char* creep_law_name(CreepModelLaw law) {
  return law == CreepModelLaw::kModes ? "modes" : "log";
}

namespace {

std::string indexed(const char* field, int k) {
  return std::string(field) + "[" + std::to_string(k) + "]";
}

// kLog: γ, t0 and the horizon.
std::optional<ParamError> check_log(const CreepParams& p) {
  if (!within(p.gamma_per_decade, 0.0, kCreepGammaMax)) {
    return bad("gamma_per_decade", p.gamma_per_decade, "0 … 0.2 (typical PZT: 0.01 … 0.02)");
  }
  if (!within(p.t0_s, kCreepT0MinS, kCreepT0MaxS)) return bad("t0_s", p.t0_s, "1e-4 … 10 s");
  if (!(p.horizon_s >= 10.0 * p.t0_s && p.horizon_s <= kCreepHorizonMaxS)) {
    return bad("horizon_s", p.horizon_s, "10·t0_s … 1e6 s");
  }
  return std::nullopt;
}

// kModes: the count, every τ_k and w_k, and their sum.
std::optional<ParamError> check_modes(const CreepParams& p) {
  if (!(p.modes >= 1 && p.modes <= kMaxCreepModes)) {
    return bad("modes", p.modes, "1 … " + std::to_string(kMaxCreepModes));
  }
  double total = 0.0;
  for (int k = 0; k < p.modes; ++k) {
    if (!within(p.tau_s[k], kCreepTauMinS, kCreepTauMaxS)) {
      return bad(indexed("tau_s", k), p.tau_s[k], "1e-5 … 1e7 s");
    }
    if (!within(p.weight[k], 0.0, kCreepModeWeightMax)) {
      return bad(indexed("weight", k), p.weight[k], "0 … 1");
    }
    total += p.weight[k];
  }
  if (total > kCreepTotalWeightMax) {
    return bad("weight", total, "a sum of at most 2", "the sum of the weights");
  }
  return std::nullopt;
}

}  // namespace

Result<CreepModel> CreepModel::make(const CreepParams& p) {
  if (p.law != CreepModelLaw::kLog && p.law != CreepModelLaw::kModes) {
    return bad("law", static_cast<double>(p.law), "log (0) or modes (1)");
  }
  if (auto e = p.law == CreepModelLaw::kLog ? check_log(p) : check_modes(p)) return *e;
  if (!within(p.sample_rate_hz, kCreepRateMinHz, kCreepRateMaxHz)) {
    return bad("sample_rate_hz", p.sample_rate_hz, "1 … 1e7 Hz");
  }
  CreepModel c;
  c.law_ = p.law;
  const double dt = 1.0 / p.sample_rate_hz;
  if (p.law == CreepModelLaw::kModes) {
    c.modes_ = p.modes;
    c.gamma_ = 1.0;
    for (int k = 0; k < c.modes_; ++k) {
      c.tau_[k] = p.tau_s[k];
      c.gain_[k] = p.weight[k];
      c.decay_[k] = std::exp(-dt / c.tau_[k]);
    }
    return c;
  }
  c.gamma_ = p.gamma_per_decade;
  // Two modes per decade, weight 1/2 each: every decade of τ adds one to the sum, as log10 does.
  const double decades = std::log10(p.horizon_s / p.t0_s);
  c.modes_ = std::min(kMaxCreepModes, static_cast<int>(std::ceil(2.0 * decades)) + 1);
  for (int k = 0; k < c.modes_; ++k) {
    // τ_k = t0·10^{k/2 + 0.44}: the offset that minimizes the worst deviation from
    // log10(1 + τ/t0) over τ ∈ [t0, 10⁴·t0] (0.07 decades; found by a scan of the offset).
    c.tau_[k] = p.t0_s * std::pow(10.0, 0.5 * k + 0.44);
    c.gain_[k] = 0.5 * c.gamma_;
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
    s += gain_[k] * (f_[k] - h_ref_);
  return s;
}

void CreepModel::step(double h) {
  for (int k = 0; k < modes_; ++k)
    f_[k] = h + decay_[k] * (f_[k] - h);
}

double CreepModel::step_creep(double tau_s) const {
  double s = 0.0;
  for (int k = 0; k < modes_; ++k)
    s += gain_[k] * (1.0 - std::exp(-tau_s / tau_[k]));
  return s;
}

double CreepModel::log_law(double tau_s) const {
  if (law_ == CreepModelLaw::kModes) return step_creep(tau_s);
  // Σ ½·(1 − e^{−τ/τ_k}), independent of γ (also γ = 0).
  double s = 0.0;
  for (int k = 0; k < modes_; ++k)
    s += 0.5 * (1.0 - std::exp(-tau_s / tau_[k]));
  return s;
}

}  // namespace spmscan
