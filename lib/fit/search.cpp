// search.cpp: which parameters an (m, n) candidate frees, and its fit in x, then in y.
#include "fit/search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace spmscan::fit_detail {
namespace {

// The fit in x leaves out the points with |y − y0| above this fraction of by: near the
// saturation points x(y) of a phase-shifted loop has a square-root singularity.
constexpr double kXStageMaxS = 0.9;

// The stage's parameters and its work into the candidate.
void add_run(Candidate& c, const LmRun& run) {
  c.p = run.p;
  c.iterations += run.iterations;
  c.evaluations += run.evaluations;
  c.status = run.status;
}

}  // namespace

// Number of Fourier coefficients of x(α) the improved model can reach for powers m, n: cos^m
// gives the harmonics of m's parity up to m, sin^n and the skew kernel σ − σⁿ those of n's
// parity up to n (with the constant term for even n), the kernel the first harmonic, x0 the
// constant (2020:3–12). Each harmonic k ≥ 1 has two coefficients, the constant one.
int harmonic_count(int m, int n) {
  const int top = std::max(m, n);
  std::vector<bool> h(static_cast<std::size_t>(top) + 1, false);
  h[0] = h[1] = true;
  for (int k = m % 2; k <= m; k += 2)
    h[static_cast<std::size_t>(k)] = true;
  for (int k = n % 2; k <= n; k += 2)
    h[static_cast<std::size_t>(k)] = true;
  int c = 0;
  for (std::size_t k = 0; k < h.size(); ++k)
    if (h[k]) c += k == 0 ? 1 : 2;
  return c;
}

// The free parameters of a model with powers m, n. In the improved model x(α) is a trigonometric
// polynomial, y = by·sin α + y0: parameters beyond the coefficients they can reach are
// redundant (they trade off exactly, e.g. skew against the phase shifts for (m, n) = (3, 3)),
// so the skew, then Δα2, then Δα1 are held at 0 until the x-shape parameters (a, bx, Δα1, Δα2,
// t, x0) are no more than harmonic_count(m, n). The m = n = 1 ellipse keeps a, bx, x0 only;
// for n = 1 the skew kernel σ − σⁿ vanishes.
std::vector<int> free_params(const FitOptions& o, int m, int n, bool improved) {
  bool d1 = improved, d2 = improved, skew = improved && o.fit_skew && n >= 2;
  const int fixed_count = 2 + (o.fit_shift ? 1 : 0);  // a, bx (and x0)
  const int room = harmonic_count(m, n);
  while (fixed_count + d1 + d2 + skew > room) {
    if (skew) {
      skew = false;
    } else if (d2) {
      d2 = false;
    } else {
      d1 = false;
    }
  }
  std::vector<int> f{kA, kBx, kBy};
  if (d1) f.push_back(kD1);
  if (d2) f.push_back(kD2);
  if (skew) f.push_back(kT);
  if (o.fit_shift) {
    f.push_back(kX0);
    f.push_back(kY0);
  }
  return f;
}

double Problem::bic(double rss, std::size_t k) const {
  const double n = static_cast<double>(x.size());  // the anchors are not data points
  return n * std::log(std::max(rss / n, 1e-300)) + static_cast<double>(k) * std::log(n);
}

bool Problem::rss_y(const Candidate& c, double& rss, double& objective) const {
  YResiduals res(x, y, xdir, c.m, c.n, anchors, hook);
  Eigen::VectorXd r(static_cast<Eigen::Index>(res.size()));
  if (!res.eval(c.p, r, nullptr)) return false;
  rss = r.head(static_cast<Eigen::Index>(x.size())).squaredNorm();
  objective = r.squaredNorm();
  return std::isfinite(objective);
}

Candidate Problem::fit_x(int m, int n, const Theta& guess) const {
  Candidate c;
  c.m = m;
  c.n = n;
  c.p = guess;
  c.free = free_params(*opt, m, n, opt->model == FitModel::kImproved);
  std::vector<std::size_t> use;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::abs((y[i] - guess[kY0]) / guess[kBy]) <= kXStageMaxS) use.push_back(i);
  }
  XResiduals res(x, y, dir, use, m, n, anchors);
  const std::vector<int> base = free_params(*opt, m, n, false);
  add_run(c, run_lm(res, c.p, base, opt->max_evaluations, opt->should_stop));
  if (c.free.size() > base.size()) {
    add_run(c, run_lm(res, c.p, c.free, opt->max_evaluations, opt->should_stop));
  }
  c.valid = rss_y(c, c.rss, c.objective);
  c.bic = c.valid ? bic(c.rss, c.free.size()) : std::numeric_limits<double>::infinity();
  return c;
}

void Problem::fit_y(Candidate& c) const {
  YResiduals res(x, y, xdir, c.m, c.n, anchors, hook);
  Candidate trial = c;
  add_run(trial, run_lm(res, c.p, c.free, opt->max_evaluations, opt->should_stop));
  double rss = 0, objective = 0;
  if (rss_y(trial, rss, objective) && (!c.valid || objective <= c.objective)) {
    trial.rss = rss;
    trial.objective = objective;
    trial.bic = bic(rss, trial.free.size());
    trial.valid = true;
    trial.refined = true;
    c = trial;
  } else {  // keep the fit in x, but count the work
    c.iterations = trial.iterations;
    c.evaluations = trial.evaluations;
    c.refined = true;
  }
}

}  // namespace spmscan::fit_detail
