// thermal_fit.cpp: the heating segment (fast triangle cycles) and the fit of ThermalModel's
// constants to the drift of the loop's centre it causes, from the sensor record.
#include "fit/thermal_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "model/param_check.hpp"

namespace spmscan {
namespace {

using check::bad;
using check::within;

// Ramps *v towards `to` at `step` per sample, appending every sample.
void ramp(std::vector<double>* d, double from, double to, double step) {
  const double n = std::ceil(std::abs(to - from) / step);
  for (double k = 1; k <= n; ++k)
    d->push_back(from + (to - from) * k / n);
}

// Per cycle: the mean sensor reading (the loop's centre), its mean time and the loss ∮ x dh.
struct Cycles {
  std::vector<double> t, centre, loss;
};

Cycles cut(std::span<const double> x, std::span<const double> y, double rate, std::size_t begin,
           std::size_t end, std::size_t n) {
  Cycles c;
  for (std::size_t b = begin; b + n <= end; b += n) {
    double sum = 0, area = 0;
    for (std::size_t k = b; k < b + n; ++k) {
      sum += y[k];
      if (k > b) area += 0.5 * (x[k] + x[k - 1]) * (y[k] - y[k - 1]);  // ∮ x dh (1995:28)
    }
    c.t.push_back((static_cast<double>(b) + 0.5 * static_cast<double>(n)) / rate);
    c.centre.push_back(sum / static_cast<double>(n));
    c.loss.push_back(std::abs(area));
  }
  return c;
}

struct Solved {
  double sse = 0, c0 = 0, v = 0, g = 0;
};

// At a given τ: u_j = a·u_{j−1} + (1 − a)·S_j·f (ThermalModel's exponential step, heat held
// over the cycle) and the linear least squares of c_j = c0 + v·(t_j − t_0) + G·u_j.
Solved solve(const Cycles& c, int skip, double period, double tau) {
  const int n = static_cast<int>(c.t.size()) - skip;
  Eigen::MatrixXd a(n, 3);
  Eigen::VectorXd b(n);
  const double decay = std::exp(-period / tau);
  double u = 0;
  for (int j = 0; j < static_cast<int>(c.t.size()); ++j) {
    // The centre is the mean over the cycle: the node at mid-cycle, heated by the cycles before.
    const double mid = u * std::exp(-0.5 * period / tau) +
                       (1 - std::exp(-0.5 * period / tau)) * c.loss[j] / period;
    u = decay * u + (1 - decay) * c.loss[j] / period;
    if (j < skip) continue;
    a.row(j - skip) << 1.0, c.t[j] - c.t[skip], mid;
    b(j - skip) = c.centre[j];
  }
  const Eigen::Vector3d p = a.colPivHouseholderQr().solve(b);
  Solved s;
  s.sse = (a * p - b).squaredNorm();
  s.c0 = p(0);
  s.v = p(1);
  s.g = p(2);
  return s;
}

}  // namespace

Result<ThermalSequence> thermal_sequence(const ThermalSequenceOptions& o) {
  if (!within(o.max_volts, 1e-3, 1e4)) return bad("max_volts", o.max_volts, "1e-3 … 1e4 V");
  if (!within(o.slew_v_per_s, 1e-3, 1e9))
    return bad("slew_v_per_s", o.slew_v_per_s, "1e-3 … 1e9 V/s");
  if (!within(o.sample_rate_hz, 10.0, 1e7))
    return bad("sample_rate_hz", o.sample_rate_hz, "10 … 1e7 Hz");
  if (!within(o.start_volts, -o.max_volts, o.max_volts))
    return bad("start_volts", o.start_volts, "within ±max_volts");
  if (!(o.amplitude > 0.0 && o.amplitude <= 1.0)) return bad("amplitude", o.amplitude, "(0, 1]");
  if (!(o.cycle_hz > 0.0 && o.cycle_hz <= o.sample_rate_hz / 20.0))
    return bad("cycle_hz", o.cycle_hz, "> 0 and ≤ sample_rate_hz / 20");
  if (!within(o.heat_s, 1.0, 1e5)) return bad("heat_s", o.heat_s, "1 … 1e5 s");
  const double a = o.amplitude * o.max_volts;
  ThermalSequence s;
  s.sample_rate_hz = o.sample_rate_hz;
  s.cycle_hz = std::min(o.cycle_hz, o.slew_v_per_s / (4.0 * a));  // a triangle climbs 4A a cycle
  // Whole samples per cycle, even (two equal strokes); the rate follows from them.
  const auto half = static_cast<std::size_t>(std::ceil(0.5 * o.sample_rate_hz / s.cycle_hz));
  s.cycle_samples = 2 * half;
  s.cycle_hz = o.sample_rate_hz / static_cast<double>(s.cycle_samples);
  const double step = o.slew_v_per_s / o.sample_rate_hz;
  ramp(&s.drive, o.start_volts, -a, step);
  s.heat_begin = s.drive.size();
  const auto cycles = static_cast<std::size_t>(std::max(1.0, std::round(o.heat_s * s.cycle_hz)));
  s.drive.reserve(s.drive.size() + cycles * s.cycle_samples);
  for (std::size_t c = 0; c < cycles; ++c) {
    for (std::size_t k = 1; k <= half; ++k)
      s.drive.push_back(-a + 2 * a * static_cast<double>(k) / static_cast<double>(half));
    for (std::size_t k = 1; k <= half; ++k)
      s.drive.push_back(a - 2 * a * static_cast<double>(k) / static_cast<double>(half));
  }
  s.heat_end = s.drive.size();
  return s;
}

Result<ThermalFit> fit_thermal(std::span<const double> drive, std::span<const double> sensor,
                               double rate, std::size_t begin, std::size_t end,
                               std::size_t cycle_samples, int skip_cycles) {
  if (sensor.size() != drive.size())
    return bad("sensor", static_cast<double>(sensor.size()), "as many samples as drive");
  if (!(rate > 0.0)) return bad("rate", rate, "> 0 Hz");
  if (!(end <= drive.size() && begin < end))
    return bad("end", static_cast<double>(end), "begin < end ≤ the record's length");
  if (cycle_samples < 4) return bad("cycle_samples", static_cast<double>(cycle_samples), "≥ 4");
  if (skip_cycles < 0) return bad("skip_cycles", skip_cycles, "≥ 0");
  const Cycles c = cut(drive, sensor, rate, begin, end, cycle_samples);
  const int used = static_cast<int>(c.t.size()) - skip_cycles;
  if (used < 20) return bad("cycles", used, "≥ 20 cycles after the skipped ones");
  const double period = static_cast<double>(cycle_samples) / rate;
  // τ on a log grid, then a golden-section refinement around the best.
  double best_tau = 1.0, best = INFINITY;
  for (int k = 0; k <= 100; ++k) {
    const double tau = std::pow(10.0, 5.0 * k / 100.0);
    const double e = solve(c, skip_cycles, period, tau).sse;
    if (e < best) best = e, best_tau = tau;
  }
  double lo = std::log(best_tau) - 0.12, hi = std::log(best_tau) + 0.12;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 40; ++it) {
    const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
    if (solve(c, skip_cycles, period, std::exp(m1)).sse <
        solve(c, skip_cycles, period, std::exp(m2)).sse)
      hi = m2;
    else
      lo = m1;
  }
  const double tau = std::clamp(std::exp(0.5 * (lo + hi)), ThermalAxisConfig::kMinTimeConstantS,
                                ThermalAxisConfig::kMaxTimeConstantS);
  const Solved s = solve(c, skip_cycles, period, tau);
  ThermalFit f;
  f.gain_nm_per_v_nm_hz = s.g;
  f.time_constant_s = tau;
  f.drift_nm_s = s.v;
  f.rms_nm = std::sqrt(s.sse / used);
  f.cycles = used;
  double loss = 0;
  for (int j = skip_cycles; j < static_cast<int>(c.loss.size()); ++j)
    loss += c.loss[j];
  f.loss_v_nm = loss / used;
  // G = direction·β·l·1e9·R·k (ThermalModel: P = S·f·k, ΔT = R·P, Δl = β·l·ΔT).
  ThermalAxisConfig& a = f.axis;
  a.beta_per_k = ThermalFit::kBetaPerK;
  a.length_m = ThermalFit::kLengthM;
  a.resistance_k_per_w = ThermalFit::kResistanceKPerW;
  a.time_constant_s = tau;
  a.direction = s.g < 0 ? -1 : 1;
  a.joule_per_v_nm =
      std::min(ThermalAxisConfig::kMaxJoulePerVNm,
               std::abs(s.g) / (a.beta_per_k * a.length_m * 1e9 * a.resistance_k_per_w));
  return f;
}

}  // namespace spmscan
