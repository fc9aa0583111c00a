// creep_holds.cpp: finding holds, checking a record, and binning each hold in log time.
#include "fit/creep_holds.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "model/param_check.hpp"

namespace spmscan {
using check::bad;

std::vector<CreepHold> find_holds(std::span<const double> x, double sample_rate_hz,
                                  double min_hold_s, double tolerance) {
  std::vector<CreepHold> holds;
  if (x.empty() || !(sample_rate_hz > 0.0)) return holds;
  const double tol = tolerance > 0.0 ? tolerance : creep_detail::default_tolerance(x);
  const auto min_n = static_cast<std::size_t>(std::max(1.0, min_hold_s * sample_rate_hz));
  std::size_t s = 0;
  for (std::size_t i = 1; i <= x.size(); ++i) {
    if (i < x.size() && std::abs(x[i] - x[s]) <= tol) continue;
    if (i - s >= min_n) holds.push_back({s, i});
    s = i;
  }
  return holds;
}

namespace creep_detail {

double default_tolerance(std::span<const double> x) {
  double m = 0.0;
  for (double v : x)
    m = std::max(m, std::abs(v));
  return 0.01 * m;
}

std::optional<ParamError> check_record(std::span<const double> x, std::span<const double> y,
                                       double rate, std::span<const CreepHold> holds,
                                       const CreepFitOptions& o) {
  if (y.size() != x.size()) return bad("y", static_cast<double>(y.size()), "as many points as x");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) return bad("x[" + std::to_string(i) + "]", x[i], "finite numbers");
    if (!std::isfinite(y[i])) return bad("y[" + std::to_string(i) + "]", y[i], "finite numbers");
  }
  if (!check::within(rate, 1e-3, 1e8)) return bad("sample_rate_hz", rate, "1e-3 … 1e8 Hz");
  if (holds.empty()) return bad("holds", 0, "at least one hold");
  std::size_t prev_end = 0;
  for (std::size_t j = 0; j < holds.size(); ++j) {
    const std::string f = "holds[" + std::to_string(j) + "]";
    const auto& h = holds[j];
    if (h.begin < prev_end) return bad(f + ".begin", double(h.begin), "≥ the previous hold's end");
    if (h.end > x.size()) return bad(f + ".end", double(h.end), "≤ the record's length");
    if (h.end < h.begin + 4)
      return bad(f + ".end", double(h.end), "at least 4 samples after begin");
    prev_end = h.end;
  }
  if (!check::within(o.settle_s, 0.0, 1e3)) return bad("settle_s", o.settle_s, "0 … 1000 s");
  if (!(o.bins_per_hold >= 4 && o.bins_per_hold <= 1000)) {
    return bad("bins_per_hold", o.bins_per_hold, "4 … 1000");
  }
  if (!(o.modes_per_decade >= 1 && o.modes_per_decade <= 4)) {
    return bad("modes_per_decade", o.modes_per_decade, "1 … 4");
  }
  if (!(o.alternations >= 1 && o.alternations <= 100)) {
    return bad("alternations", o.alternations, "1 … 100");
  }
  if (!check::within(o.bic_margin, 0.0, 1e6)) return bad("bic_margin", o.bic_margin, "0 … 1e6");
  if (!check::within(o.level_window_s, 0.0, 1e6)) {
    return bad("level_window_s", o.level_window_s, "0 … 1e6 s");
  }
  return std::nullopt;
}

std::size_t ramp_start(std::span<const double> x, std::size_t begin, std::size_t lo, double tol) {
  std::size_t i = begin;
  while (i > lo && std::abs(x[i] - x[i - 1]) > 0.1 * tol)
    --i;
  return i;
}

namespace {

// Averages samples [b, e) of one hold into log-spaced bins of the time after its step.
void bin_hold(std::span<const double> y, double rate, int hold, double t_step, std::size_t b,
              std::size_t e, int bins, Prepared& p) {
  const double tau_a = std::max(static_cast<double>(b) / rate - t_step, 0.5 / rate);
  const double tau_b = std::max(static_cast<double>(e) / rate - t_step, tau_a * 1.0001);
  const double scale = bins / std::log(tau_b / tau_a);
  std::vector<double> st(bins, 0.0), sy(bins, 0.0);
  std::vector<int> n(bins, 0);
  for (std::size_t i = b; i < e; ++i) {
    const double t = static_cast<double>(i) / rate;
    const double tau = std::max(t - t_step, tau_a);
    const int k = std::clamp(static_cast<int>(scale * std::log(tau / tau_a)), 0, bins - 1);
    st[k] += t;
    sy[k] += y[i];
    ++n[k];
  }
  for (int k = 0; k < bins; ++k) {
    if (n[k] > 0) p.obs.push_back({hold, st[k] / n[k], sy[k] / n[k]});
  }
  p.first_tau_s = std::min(p.first_tau_s, tau_a);
}

// The mean sensor reading over up to 16 samples before r at the drive of sample r.
double level_before(std::span<const double> x, std::span<const double> y, std::size_t r,
                    double tol) {
  double s = y[r];
  int n = 1;
  for (std::size_t i = r; i > 0 && n < 16 && std::abs(x[i - 1] - x[r]) <= tol; --i, ++n)
    s += y[i - 1];
  return s / n;
}

}  // namespace

Prepared prepare(std::span<const double> x, std::span<const double> y, double rate,
                 std::span<const CreepHold> holds, const CreepFitOptions& o) {
  Prepared p;
  p.first_tau_s = 1e300;
  p.independent = o.independent_holds;
  const double tol = default_tolerance(x);
  std::size_t prev_end = 0;
  for (std::size_t j = 0; j < holds.size(); ++j) {
    const auto& h = holds[j];
    const std::size_t r = ramp_start(x, h.begin, prev_end, tol);
    p.befores.push_back(level_before(x, y, r, tol));
    if (j == 0) p.before = p.befores.front();
    p.step_t.push_back(0.5 * static_cast<double>(r + h.begin) / rate);
    const auto skip = static_cast<std::size_t>(std::ceil(o.settle_s * rate));
    const std::size_t b = std::min(h.begin + skip, h.end - 2);
    bin_hold(y, rate, static_cast<int>(j), p.step_t[j], b, h.end, o.bins_per_hold, p);
    prev_end = h.end;
  }
  p.span_s = static_cast<double>(holds.back().end) / rate - p.step_t.front();
  return p;
}

}  // namespace creep_detail
}  // namespace spmscan
