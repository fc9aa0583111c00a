// creep.cpp: the log-spaced mode banks of the power and logarithmic creep laws and their recursion.
#include "sim/creep.hpp"

#include <cmath>

#include "model/param_check.hpp"

namespace spmscan {

using check::bad;
using check::within;

namespace {

// Modes τ_k = min_time_s·10^{k/modes_per_decade} not beyond the horizon (a hair of slack, so
// that a horizon an exact number of decades away is included despite rounding).
int mode_count(const CreepConfig& c) {
  const double d = std::log10(c.horizon_s / c.min_time_s);
  return static_cast<int>(std::floor(c.modes_per_decade * d + 1e-9)) + 1;
}

// The slow end of an evenly weighted bank rolls off over about two decades below the horizon
// (a fifth of γ per decade lost at horizon/10). First the modes a continued bank would have
// beyond the horizon are lumped into the slowest one (for τ ≪ their time constants they
// act as one slow mode: Σ_j w·10^{−j/mpd} = w/(10^{1/mpd} − 1)); that keeps the law to 0.1 %
// up to horizon/10. Then the weights of the slowest mode and of one half a decade faster are
// refitted by least squares to S(τ) − S(t0) = γ·log10(τ/t0), τ log-spaced over [t0, horizon],
// which keeps it to 0.4 % up to the horizon (2 % at one mode per decade).
void shape_slow_end(const CreepConfig& c, const std::array<double, kMaxSimCreepModes>& tau,
                    int modes, std::array<double, kMaxSimCreepModes>& w) {
  const int mpd = c.modes_per_decade;
  w[modes - 1] += w[modes - 1] / (std::pow(10.0, 1.0 / mpd) - 1.0);
  const int i0 = modes - 1 - std::max(1, mpd / 2), i1 = modes - 1;
  if (i0 < 0) return;
  auto basis = [&](int k, double t) { return std::exp(-c.t0_s / tau[k]) - std::exp(-t / tau[k]); };
  double a00 = 0, a01 = 0, a11 = 0, b0 = 0, b1 = 0;
  const double lo = std::log10(c.t0_s), hi = std::log10(c.horizon_s);
  for (double lt = lo; lt <= hi + 1e-9; lt += 0.02) {
    const double t = std::pow(10.0, lt);
    double r = c.gamma_per_decade * (lt - lo);
    for (int k = 0; k < modes; ++k) {
      if (k != i0 && k != i1) r -= w[k] * basis(k, t);
    }
    const double p = basis(i0, t), q = basis(i1, t);
    a00 += p * p;
    a01 += p * q;
    a11 += q * q;
    b0 += p * r;
    b1 += q * r;
  }
  const double det = a00 * a11 - a01 * a01;
  const double x0 = (b0 * a11 - b1 * a01) / det, x1 = (a00 * b1 - a01 * b0) / det;
  // A negative weight would make the step response non-monotone: keep the lumped bank then.
  if (std::isfinite(x0) && std::isfinite(x1) && x0 >= 0.0 && x1 >= 0.0) {
    w[i0] = x0;
    w[i1] = x1;
  }
}

// Power law (sim:C3): the spectrum τ^α sampled every Δln τ = ln 10/mpd, scaled by K·α/Γ(1−α)
// and t0^{−α}. Modes beyond the horizon act on τ ≪ their time constants as τ/τ_j: their sum
// w_last·Σ_{j≥1} r^j, r = 10^{(α−1)/mpd}, is lumped into the slowest mode.
void power_weights(const CreepConfig& c, const std::array<double, kMaxSimCreepModes>& tau,
                   int modes, std::array<double, kMaxSimCreepModes>& w) {
  const double a = c.exponent, mpd = c.modes_per_decade;
  const double k = c.gamma_per_decade / (a * std::log(10.0));
  const double scale = k * a / std::tgamma(1.0 - a) * std::log(10.0) / mpd;
  for (int i = 0; i < modes; ++i)
    w[i] = scale * std::pow(tau[i] / c.t0_s, a);
  const double r = std::pow(10.0, (a - 1.0) / mpd);
  w[modes - 1] += w[modes - 1] * r / (1.0 - r);
}

}  // namespace

double creep_law(const CreepConfig& c, double tau_s) {
  if (c.law == CreepLaw::kLog) return 1.0 + c.gamma_per_decade * std::log10(tau_s / c.t0_s);
  const double k = c.gamma_per_decade / (c.exponent * std::log(10.0));
  return 1.0 + k * (std::pow(tau_s / c.t0_s, c.exponent) - 1.0);  // (sim:C1)
}

Result<CreepConfig> validate(const CreepConfig& c, const std::string& prefix) {
  if (!within(c.gamma_per_decade, 0.0, 0.2)) {
    return bad(prefix + "gamma_per_decade", c.gamma_per_decade,
               "0 … 0.2 per decade (typical PZT: 0.01 … 0.02)");
  }
  if (c.law != CreepLaw::kPower && c.law != CreepLaw::kLog) {
    return bad(prefix + "law", static_cast<double>(c.law), "\"power\" or \"log\"");
  }
  if (c.law == CreepLaw::kPower && !within(c.exponent, kMinCreepExponent, kMaxCreepExponent)) {
    return bad(prefix + "exponent", c.exponent,
               check::num(kMinCreepExponent) + " … " + check::num(kMaxCreepExponent));
  }
  if (!within(c.t0_s, 1e-4, 100.0)) return bad(prefix + "t0_s", c.t0_s, "1e-4 … 100 s");
  if (!within(c.min_time_s, 1e-7, c.t0_s)) {
    return bad(prefix + "min_time_s", c.min_time_s, "1e-7 s … t0_s");
  }
  if (!within(c.horizon_s, 10.0 * c.t0_s, 1e7)) {
    return bad(prefix + "horizon_s", c.horizon_s, "10·t0_s … 1e7 s");
  }
  if (c.modes_per_decade < 1 || c.modes_per_decade > 8) {
    return bad(prefix + "modes_per_decade", c.modes_per_decade, "an integer 1 … 8");
  }
  const int modes = mode_count(c);
  if (modes > kMaxSimCreepModes) {
    return bad(prefix + "modes_per_decade", c.modes_per_decade,
               "at most " + std::to_string(kMaxSimCreepModes) +
                   " modes over log10(horizon_s/min_time_s) decades",
               "the bank would need " + std::to_string(modes) + " modes");
  }
  return c;
}

Result<Creep> Creep::make(const CreepConfig& c, double sample_rate_Hz) {
  auto ok = validate(c);
  if (!ok) return ok.error();
  Creep k;
  k.enabled_ = c.enabled;
  if (!c.enabled) return k;
  k.modes_ = mode_count(c);
  const double dt = 1.0 / sample_rate_Hz;
  for (int i = 0; i < k.modes_; ++i) {
    k.w_[i] = c.gamma_per_decade / c.modes_per_decade;  // (sim:C2); kPower overwrites below
    k.tau_[i] = c.min_time_s * std::pow(10.0, static_cast<double>(i) / c.modes_per_decade);
    // −expm1 keeps 1 − e^{−dt/τ} accurate when dt ≪ τ (slow modes at a high sample rate).
    k.alpha_[i] = -std::expm1(-dt / k.tau_[i]);
  }
  if (c.law == CreepLaw::kLog) {
    shape_slow_end(c, k.tau_, k.modes_, k.w_);
  } else {
    power_weights(c, k.tau_, k.modes_, k.w_);
  }
  double anchor = 0.0, total = 0.0;
  for (int i = 0; i < k.modes_; ++i) {
    anchor += k.w_[i] * -std::expm1(-c.t0_s / k.tau_[i]);
    total += k.w_[i];
  }
  k.anchor_ = anchor;
  k.total_ = total;
  return k;
}

void Creep::reset(double h) {
  z_.fill(h);
}

double Creep::step(double h) {
  if (!enabled_) return h;
  // The output uses the modes before this sample's update, so that a step at sample i gives
  // exactly 1 − C at sample i and step_response(j·dt) at sample i + j.
  double s = 0.0;
  for (int i = 0; i < modes_; ++i) {
    s += w_[i] * z_[i];
    z_[i] += alpha_[i] * (h - z_[i]);
  }
  return (1.0 - anchor_) * h + s;
}

double Creep::step_response(double tau_s) const {
  if (!enabled_) return 1.0;
  double s = 0.0;
  for (int i = 0; i < modes_; ++i)
    s += w_[i] * -std::expm1(-tau_s / tau_[i]);
  return 1.0 - anchor_ + s;
}

}  // namespace spmscan
