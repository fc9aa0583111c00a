// piezo.cpp: validation, calibration and the per-sample chain of the simulated axis.
#include "sim/piezo.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/param_check.hpp"

namespace spmscan {

using check::bad;
using check::within;

Result<PiezoConfig> validate(const PiezoConfig& c) {
  if (!within(c.sample_rate_Hz, 1.0, 1e8)) {
    return bad("sample_rate_Hz", c.sample_rate_Hz, "1 … 1e8 Hz");
  }
  if (auto r = validate(c.hysteresis, "hysteresis."); !r) return r.error();
  if (auto r = validate(c.play, c.hysteresis.v_sat_V, "play."); !r) return r.error();
  if (auto r = validate(c.relays, c.hysteresis.v_sat_V, "relays."); !r) return r.error();
  if (auto r = validate(c.creep, "creep."); !r) return r.error();
  if (c.creep.enabled && !(c.creep.min_time_s * c.sample_rate_Hz >= 1.0)) {
    // Modes faster than a sample would act within one sample: meaningless, and a sign of units.
    return bad("creep.min_time_s", c.creep.min_time_s,
               "at least one sample period, 1/sample_rate_Hz");
  }
  if (auto r = validate(c.mechanics, "mechanics."); !r) return r.error();
  if (auto r = validate(c.drift, "drift."); !r) return r.error();
  if (auto r = validate(c.self_heating, "self_heating."); !r) return r.error();
  if (auto r = validate(c.noise, "noise."); !r) return r.error();
  return c;
}

Result<PiezoConfig> calibrate(const PiezoConfig& c, double v_peak_V, double y_peak_nm) {
  if (auto r = validate(c); !r) return r.error();
  if (!within(v_peak_V, 1e-3 * c.hysteresis.v_sat_V, 10.0 * c.hysteresis.v_sat_V)) {
    return bad("v_peak_V", v_peak_V, "1e-3 … 10 times hysteresis.v_sat_V");
  }
  if (!within(y_peak_nm, 1e-6, 1e9)) return bad("y_peak_nm", y_peak_nm, "1e-6 … 1e9 nm");
  Preisach p = Preisach::make(c.hysteresis).value();
  PlayBank b = PlayBank::make(c.play, c.hysteresis.v_sat_V).value();
  RelayBank q = RelayBank::make(c.relays, c.hysteresis.v_sat_V).value();
  auto step = [&](double v) { return p.step(v) + b.step(v) + q.step(v); };
  // From negative saturation up to +v, down to −v, up to +v: wipe-out makes the loop closed
  // from the first reversal on, and the operators are rate-independent, so the extrema suffice.
  step(v_peak_V);
  const double lo = step(-v_peak_V);
  const double hi = step(v_peak_V);
  const double half = 0.5 * (hi - lo);
  if (!(half > 0.0)) {
    return bad("v_peak_V", v_peak_V, "a drive that moves the scanner", "the cycle spans nothing");
  }
  PiezoConfig out = c;
  out.hysteresis.y_sat_nm = c.hysteresis.y_sat_nm * y_peak_nm / half;
  for (double& w : out.play.weights_nm_per_V)
    w = w * y_peak_nm / half;
  for (double& w : out.relays.weights_nm)
    w = w * y_peak_nm / half;
  if (auto r = validate(out); !r) return r.error();
  return out;
}

Result<SimPiezo> SimPiezo::make(const PiezoConfig& c) {
  if (auto r = validate(c); !r) return r.error();
  auto p = Preisach::make(c.hysteresis);
  if (!p) return p.error();
  auto b = PlayBank::make(c.play, c.hysteresis.v_sat_V);
  if (!b) return b.error();
  auto q = RelayBank::make(c.relays, c.hysteresis.v_sat_V);
  if (!q) return q.error();
  auto k = Creep::make(c.creep, c.sample_rate_Hz);
  if (!k) return k.error();
  auto m = Mechanics::make(c.mechanics, c.sample_rate_Hz);
  if (!m) return m.error();
  // The linear gain between the saturation points: the reversible part of the loss (sh:1).
  Preisach& pr = p.value();
  PlayBank& pb = b.value();
  RelayBank& rb = q.value();
  auto at = [&](int side) {
    pr.reset(side);
    pb.reset(side);
    rb.reset(side);
    return pr.output() + pb.output() + rb.output();
  };
  const double gain = (at(1) - at(-1)) / (2.0 * c.hysteresis.v_sat_V);
  auto h = SelfHeating::make(c.self_heating, c.sample_rate_Hz, gain);
  if (!h) return h.error();
  SimPiezo s(c, std::move(p.value()), std::move(b.value()), std::move(q.value()), k.value(),
             m.value(), h.value());
  s.reset(-1);
  return s;
}

SimPiezo::SimPiezo(const PiezoConfig& c, Preisach p, PlayBank b, RelayBank r, Creep k, Mechanics m,
                   SelfHeating h)
    : cfg_(c),
      preisach_(std::move(p)),
      play_(std::move(b)),
      relays_(std::move(r)),
      creep_(k),
      mech_(m),
      heating_(h),
      drift_(c.drift, c.sample_rate_Hz),
      normal_(c.noise.seed),
      dt_(1.0 / c.sample_rate_Hz),
      sigma_(c.noise.enabled ? c.noise.sigma_nm : 0.0),
      lag_(c.noise.enabled && c.noise.bandwidth_Hz > 0.0
               ? -std::expm1(-2.0 * std::numbers::pi * c.noise.bandwidth_Hz / c.sample_rate_Hz)
               : 1.0),
      offset_(c.noise.enabled ? c.noise.offset_nm : 0.0) {}

// At rest at hysteretic displacement h reached at `volts`: creep, mechanics, heat and sensor.
void SimPiezo::settle(double volts, double h) {
  hysteretic_ = h;
  creep_.reset(h);
  mech_.reset(creep_.static_gain() * h);
  heating_.reset(volts, h);
  true_ = mech_.position();
  sensed_ = true_;
}

void SimPiezo::reset(int at) {
  preisach_.reset(at);
  play_.reset(at);
  relays_.reset(at);
  const double h = preisach_.output() + play_.output() + relays_.output();
  settle(at * cfg_.hysteresis.v_sat_V, h);
  drift_.reset();
  samples_ = 0;
}

void SimPiezo::reset_at(double volts) {
  reset(0);
  if (volts == 0.0) return;
  const double h = preisach_.step(volts) + play_.step(volts) + relays_.step(volts);
  settle(volts, h);
}

double SimPiezo::step(double volts) {
  const double h = preisach_.step(volts) + play_.step(volts) + relays_.step(volts);
  hysteretic_ = h;
  const double crept = creep_.step(h);
  const double x = mech_.step(crept);
  true_ = x + drift_.step() + heating_.step(volts, h);
  sensed_ = lag_ == 1.0 ? true_ : sensed_ + lag_ * (true_ - sensed_);
  ++samples_;
  return true_;
}

double SimPiezo::sensor() const {
  return sensed_ + offset_ + (samples_ == 0 ? 0.0 : noise(samples_ - 1));
}

std::size_t SimPiezo::step_block(std::span<const double> volts, std::span<double> true_nm,
                                 std::span<double> sensor_nm) {
  std::size_t n = std::min(volts.size(), true_nm.size());
  if (!sensor_nm.empty()) n = std::min(n, sensor_nm.size());
  for (std::size_t i = 0; i < n; ++i) {
    true_nm[i] = step(volts[i]);
    if (!sensor_nm.empty()) sensor_nm[i] = sensor();
  }
  return n;
}

}  // namespace spmscan
