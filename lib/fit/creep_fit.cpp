// creep_fit.cpp: the log law and the mode bank fitted to binned holds by alternating least squares.
#include "fit/creep_fit.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <functional>

#include "fit/creep_holds.hpp"
#include "fit/creep_nnls.hpp"
#include "model/param_check.hpp"

namespace spmscan {
namespace {
using creep_detail::Prepared;

// A law as non-negative coefficients θ_k of basis functions φ_k(τ) of the time after a step.
using Basis = std::function<double(int k, double tau_s)>;

struct Alternated {
  Eigen::VectorXd levels;  // L_{−1}, L_0 … L_{J−1}
  Eigen::VectorXd theta;   // θ_k
  double rss = 0.0;
};

// Φ(o, i, k) = φ_k(t_o − t_i) for every observation o and every step i ≤ hold(o).
struct Table {
  int holds = 0, k = 0;
  std::vector<double> v;  // [o][i][k]
  double at(std::size_t o, int i, int k_) const { return v[(o * holds + i) * k + k_]; }
};

Table tabulate(const Prepared& p, int k, const Basis& phi) {
  Table t{static_cast<int>(p.step_t.size()), k, {}};
  t.v.assign(p.obs.size() * t.holds * k, 0.0);
  for (std::size_t o = 0; o < p.obs.size(); ++o) {
    for (int i = p.first(p.obs[o].hold); i <= p.obs[o].hold; ++i) {
      for (int m = 0; m < k; ++m)
        t.v[(o * t.holds + i) * k + m] = phi(m, p.obs[o].t_s - p.step_t[i]);
    }
  }
  return t;
}

// The levels given the law: y_o = L_{j} + Σ_{i≤j} (L_i − L_{i−1})·c(t_o − t_i) (for independent
// holds only i = j, from the hold's own starting level), plus a row per chain of steps that
// holds its starting level at the sensor's reading where the drive began to move into it (seen
// otherwise only through the product of the first step and the law: not identifiable).
Eigen::VectorXd solve_levels(const Prepared& p, const Table& t, const Eigen::VectorXd& theta) {
  const auto n = static_cast<Eigen::Index>(p.obs.size());
  const int chains = p.independent ? p.holds() : 1;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + chains, p.columns());
  Eigen::VectorXd b(n + chains);
  for (Eigen::Index o = 0; o < n; ++o) {
    const int j = p.obs[o].hold;
    a(o, j + 1) += 1.0;
    for (int i = p.first(j); i <= j; ++i) {
      double c = 0.0;
      for (int m = 0; m < t.k; ++m)
        c += theta(m) * t.at(o, i, m);
      a(o, i + 1) += c;
      a(o, p.prev_col(i)) -= c;
    }
    b(o) = p.obs[o].y;
  }
  for (int c = 0; c < chains; ++c) {
    a(n + c, p.prev_col(c)) = 1e3;
    b(n + c) = 1e3 * p.befores[c];
  }
  return a.colPivHouseholderQr().solve(b);
}

// The law given the levels: y_o − L_j = Σ_k θ_k·Σ_{i≤j} ΔL_i·φ_k(t_o − t_i), θ ≥ 0, θ ≤ cap.
Eigen::VectorXd solve_law(const Prepared& p, const Table& t, const Eigen::VectorXd& lv,
                          double cap) {
  const auto n = static_cast<Eigen::Index>(p.obs.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, t.k);
  Eigen::VectorXd r(n);
  for (Eigen::Index o = 0; o < n; ++o) {
    const int j = p.obs[o].hold;
    for (int i = p.first(j); i <= j; ++i) {
      const double step = lv(i + 1) - lv(p.prev_col(i));
      for (int m = 0; m < t.k; ++m)
        a(o, m) += step * t.at(o, i, m);
    }
    r(o) = p.obs[o].y - lv(j + 1);
  }
  return nnls(a, r).cwiseMin(cap);
}

double rss_of(const Prepared& p, const Table& t, const Eigen::VectorXd& lv,
              const Eigen::VectorXd& theta) {
  double s = 0.0;
  for (std::size_t o = 0; o < p.obs.size(); ++o) {
    const int j = p.obs[o].hold;
    double m = lv(j + 1);
    for (int i = p.first(j); i <= j; ++i) {
      double c = 0.0;
      for (int k = 0; k < t.k; ++k)
        c += theta(k) * t.at(o, i, k);
      m += (lv(i + 1) - lv(p.prev_col(i))) * c;
    }
    s += (m - p.obs[o].y) * (m - p.obs[o].y);
  }
  return s;
}

// From `start` levels (or, empty, the levels without creep), `rounds` of law ↔ levels.
Alternated alternate(const Prepared& p, int k, const Basis& phi, double cap, int rounds,
                     const Eigen::VectorXd& start = {}) {
  const Table t = tabulate(p, k, phi);
  Alternated r;
  r.theta = Eigen::VectorXd::Zero(k);
  r.levels = start.size() > 0 ? start : solve_levels(p, t, r.theta);
  for (int it = 0; it < rounds; ++it) {
    r.theta = solve_law(p, t, r.levels, cap);
    r.levels = solve_levels(p, t, r.theta);
  }
  r.rss = rss_of(p, t, r.levels, r.theta);
  return r;
}

double bic(double rss, std::size_t n, int k) {
  const double nn = static_cast<double>(n);
  return nn * std::log(std::max(rss, 1e-300) / nn) + k * std::log(nn);
}

// (a) γ for each t0 of the grid; the best in RSS.
CreepLawFit fit_log(const Prepared& p, double rate, const CreepFitOptions& o, Alternated& best,
                    bool& stopped) {
  CreepLawFit f;
  double best_rss = INFINITY;
  for (int g = 0; g <= 30; ++g) {
    if (o.should_stop && o.should_stop()) {
      stopped = true;
      break;
    }
    const double t0 = kCreepT0MinS * std::pow(10.0, g / 6.0);
    const CreepModel unit = CreepModel::make({.gamma_per_decade = 0.0, .t0_s = t0}).value();
    auto r = alternate(
        p, 1, [&](int, double tau) { return unit.log_law(tau); }, kCreepGammaMax, o.alternations);
    if (r.rss < best_rss) {
      best_rss = r.rss;
      best = r;
      f.params = {.gamma_per_decade = r.theta(0), .t0_s = t0, .sample_rate_hz = rate};
    }
  }
  f.parameters = 2;
  return f;
}

// (b) non-negative w_k at τ_k log-spaced from the first observed time to ten times the record.
// Starts from the levels of the log law's fit (the alternation is slow from scratch).
CreepLawFit fit_modes(const Prepared& p, double rate, const CreepFitOptions& o,
                      const Eigen::VectorXd& start, Alternated& r) {
  const double lo = std::max(p.first_tau_s, kCreepTauMinS);
  const double hi = std::clamp(10.0 * p.span_s, lo * 10.0, kCreepTauMaxS);
  const int k = std::min(
      kMaxCreepModes, static_cast<int>(std::floor(o.modes_per_decade * std::log10(hi / lo))) + 1);
  std::array<double, kMaxCreepModes> tau{};
  for (int m = 0; m < k; ++m)
    tau[m] = lo * std::pow(hi / lo, k > 1 ? double(m) / (k - 1) : 0.0);
  r = alternate(
      p, k, [&](int m, double t) { return 1.0 - std::exp(-t / tau[m]); }, kCreepModeWeightMax,
      2 * o.alternations, start);
  CreepLawFit f;
  f.params = {.sample_rate_hz = rate, .law = CreepModelLaw::kModes};
  double total = 0.0;
  for (int m = 0; m < k; ++m) {
    if (r.theta(m) <= 0.0) continue;
    f.params.tau_s[f.params.modes] = tau[m];
    f.params.weight[f.params.modes] = r.theta(m);
    ++f.params.modes;
    total += r.theta(m);
  }
  if (total > kCreepTotalWeightMax) {
    for (int m = 0; m < f.params.modes; ++m)
      f.params.weight[m] *= kCreepTotalWeightMax / total;
  }
  f.parameters = f.params.modes;
  return f;
}

}  // namespace

Result<CreepFitResult> fit_creep(std::span<const double> x, std::span<const double> y,
                                 double sample_rate_hz, std::span<const CreepHold> holds,
                                 const CreepFitOptions& options) {
  if (auto e = creep_detail::check_record(x, y, sample_rate_hz, holds, options)) return *e;
  const Prepared p = creep_detail::prepare(x, y, sample_rate_hz, holds, options);
  const int levels = static_cast<int>(holds.size()) + 1;
  if (p.obs.size() < static_cast<std::size_t>(levels + 4)) {
    return check::bad("holds", static_cast<double>(p.obs.size()),
                      "enough samples for more time bins than levels + 4", "too short holds");
  }
  CreepFitResult res;
  res.observations = static_cast<int>(p.obs.size());
  Alternated al, am;
  res.log = fit_log(p, sample_rate_hz, options, al, res.stopped);
  if (res.stopped || (options.should_stop && options.should_stop())) {
    res.stopped = true;
    return res;
  }
  res.log.rms = std::sqrt(al.rss / p.obs.size());
  res.log.bic = bic(al.rss, p.obs.size(), levels + res.log.parameters);
  res.modes = fit_modes(p, sample_rate_hz, options, al.levels, am);
  res.modes.rms = std::sqrt(am.rss / p.obs.size());
  res.modes.bic = bic(am.rss, p.obs.size(), levels + res.modes.parameters);
  const bool modes = res.modes.params.modes > 0 && res.modes.bic < res.log.bic - options.bic_margin;
  res.law = modes ? CreepModelLaw::kModes : CreepModelLaw::kLog;
  res.params = modes ? res.modes.params : res.log.params;
  const Eigen::VectorXd& lv = modes ? am.levels : al.levels;
  res.levels.assign(lv.data(), lv.data() + levels);
  double s2 = 0.0;
  for (int j = 0; j < p.holds(); ++j)
    s2 += (lv(j + 1) - lv(p.prev_col(j))) * (lv(j + 1) - lv(p.prev_col(j)));
  res.step_rms = std::sqrt(s2 / p.holds());
  return res;
}

}  // namespace spmscan
