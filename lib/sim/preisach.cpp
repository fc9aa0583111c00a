// preisach.cpp: weight tables, the exact Everett function and the staircase memory.
#include "sim/preisach.hpp"

#include <algorithm>
#include <cmath>

#include "model/param_check.hpp"

namespace spmscan {

using check::bad;
using check::within;

Result<PreisachConfig> validate(const PreisachConfig& c, const std::string& prefix) {
  if (!within(c.v_sat_V, 1e-3, 1e4)) return bad(prefix + "v_sat_V", c.v_sat_V, "1e-3 … 1e4 V");
  if (!within(c.y_sat_nm, 1e-6, 1e9)) return bad(prefix + "y_sat_nm", c.y_sat_nm, "1e-6 … 1e9 nm");
  if (!within(c.reversible_fraction, 0.0, 0.99)) {
    return bad(prefix + "reversible_fraction", c.reversible_fraction, "0 … 0.99",
               "the rest is carried by the relays, which need some weight");
  }
  if (!within(c.coercive_V, 1e-6 * c.v_sat_V, 10.0 * c.v_sat_V)) {
    return bad(prefix + "coercive_V", c.coercive_V, "1e-6 … 10 times v_sat_V");
  }
  if (!within(c.coercive_spread, 0.05, 3.0)) {
    return bad(prefix + "coercive_spread", c.coercive_spread, "0.05 … 3 (σ of ln hc)");
  }
  if (!within(c.interaction_V, 1e-3 * c.v_sat_V, 100.0 * c.v_sat_V)) {
    return bad(prefix + "interaction_V", c.interaction_V, "1e-3 … 100 times v_sat_V");
  }
  if (c.levels < 8 || c.levels > 1024) {
    return bad(prefix + "levels", c.levels, "an integer 8 … 1024");
  }
  if (c.max_turning_points < 4 || c.max_turning_points > 4096) {
    return bad(prefix + "max_turning_points", c.max_turning_points, "an integer 4 … 4096");
  }
  return c;
}

Result<Preisach> Preisach::make(const PreisachConfig& c) {
  auto ok = validate(c);
  if (!ok) return ok.error();
  Preisach p;
  p.cfg_ = c;
  const int n = c.levels;
  p.n_lev_ = n;
  p.vsat_ = c.v_sat_V;
  p.h_ = 2.0 * c.v_sat_V / n;
  p.inv_h_ = n / (2.0 * c.v_sat_V);
  const std::size_t cells = static_cast<std::size_t>(n + 1) * static_cast<std::size_t>(n + 1);
  auto tab = std::make_shared<Tables>();
  std::vector<double>& m = tab->m;
  std::vector<double>& row = tab->row;
  std::vector<double>& col = tab->col;
  std::vector<double>& grid = tab->grid;
  m.assign(cells, 0.0);
  row.assign(cells, 0.0);
  col.assign(cells, 0.0);
  grid.assign(cells, 0.0);

  // Density at a cell's centroid times its area: lognormal in hc (no relay of zero width, so
  // the reversible part is the linear term alone), Gaussian in hi.
  const double ln_med = std::log(c.coercive_V);
  const double s2 = 2.0 * c.coercive_spread * c.coercive_spread;
  const double i2 = 2.0 * c.interaction_V * c.interaction_V;
  auto density = [&](double alpha, double beta) {
    const double hc = 0.5 * (alpha - beta), hi = 0.5 * (alpha + beta);
    const double l = std::log(hc) - ln_med;
    return std::exp(-l * l / s2 - hi * hi / i2) / hc;
  };
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j) {
      double w;
      if (j < i) {
        w = density(p.node(i) + 0.5 * p.h_, p.node(j) + 0.5 * p.h_);
      } else {  // half cell below the diagonal α = β: centroid at (2/3, 1/3) of the cell
        w = 0.5 * density(p.node(i) + 2.0 * p.h_ / 3.0, p.node(i) + p.h_ / 3.0);
      }
      m[p.idx(i, j)] = w;
      total += w;
    }
  }
  for (double& w : m)
    w /= total;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j <= i; ++j)
      row[p.idx(i, j + 1)] = row[p.idx(i, j)] + m[p.idx(i, j)];
  }
  for (int j = 0; j < n; ++j) {
    for (int i = j; i < n; ++i)
      col[p.idx(j, i + 1)] = col[p.idx(j, i)] + m[p.idx(i, j)];
  }
  // G(hi, lo) = G(hi − 1, lo) + the cells of row hi − 1 with β index ≥ lo.
  for (int hi = 1; hi <= n; ++hi) {
    for (int lo = 0; lo < hi; ++lo) {
      grid[p.idx(hi, lo)] =
          grid[p.idx(hi - 1, lo)] + row[p.idx(hi - 1, hi)] - row[p.idx(hi - 1, lo)];
    }
  }
  p.m_ = m.data();
  p.row_ = row.data();
  p.col_ = col.data();
  p.grid_ = grid.data();
  p.tables_ = std::move(tab);
  p.rev_gain_ = c.y_sat_nm * c.reversible_fraction / c.v_sat_V;
  p.hyst_gain_ = c.y_sat_nm * (1.0 - c.reversible_fraction);
  // One spare slot: a push may overfill by one before the smallest loop is merged away.
  p.cap_ = c.max_turning_points;
  p.t_.assign(static_cast<std::size_t>(p.cap_) + 1, 0.0);
  p.p_.assign(static_cast<std::size_t>(p.cap_) + 1, 0.0);
  p.reset(-1);
  return p;
}

void Preisach::reset(int at) {
  t_[0] = -vsat_;
  p_[0] = 0.0;
  if (at > 0) {  // came up from the bottom to +v_sat: one turning point at the top
    t_[1] = vsat_;
    p_[1] = everett(vsat_, -vsat_);
    n_ = 2;
    dir_ = -1;
    u_ = vsat_;
    up_ = 1.0;
  } else {
    n_ = 1;
    dir_ = 1;
    u_ = -vsat_;
    up_ = 0.0;
  }
  v_ = u_;
  y_ = hyst_gain_ * (2.0 * up_ - 1.0) + rev_gain_ * v_;
  merges_ = 0;
  merge_error_ = 0.0;
  if (at == 0) {
    // AC demagnetization: alternate with a linearly decaying amplitude down to 0 V. The pairs
    // nest, so a memory of fewer than 130 turning points merges some of them on the way.
    const int pairs = 64;
    for (int k = 0; k < pairs; ++k) {
      const double amp = vsat_ * (1.0 - static_cast<double>(k) / pairs);
      step(amp);
      step(-amp);
    }
    step(0.0);
    merges_ = 0;
    merge_error_ = 0.0;
  }
}

double Preisach::everett(double alpha, double beta) const {
  // Cell and fraction of each threshold; the top node belongs to the last cell (fraction 1).
  const double ta = (alpha + vsat_) * inv_h_, tb = (beta + vsat_) * inv_h_;
  const int p = std::clamp(static_cast<int>(ta), 0, n_lev_ - 1);
  const int q = std::clamp(static_cast<int>(tb), 0, n_lev_ - 1);
  const double a = std::clamp(ta - p, 0.0, 1.0), b = std::clamp(tb - q, 0.0, 1.0);
  if (p == q) {  // both in one diagonal half cell: a triangle of side (a − b)·h
    const double d = std::max(a - b, 0.0);
    return d * d * m_[idx(p, p)];
  }
  const double b1 = 1.0 - b;
  const double full = grid_[idx(p, q + 1)];  // whole cells strictly between the two
  const double row = a * (row_[idx(p, p)] - row_[idx(p, q + 1)]) + a * a * m_[idx(p, p)];
  const double col = b1 * (col_[idx(q, p)] - col_[idx(q, q + 1)]) + b1 * b1 * m_[idx(q, q)];
  return full + row + col + a * b1 * m_[idx(p, q)];
}

double Preisach::segment(double from, double to) const {
  // A rising run switches up the triangle under it, a falling run switches it down.
  return to >= from ? everett(to, from) : -everett(from, to);
}

void Preisach::rebuild_prefix(int from) {
  for (int k = std::max(from, 1); k < n_; ++k)
    p_[k] = p_[k - 1] + segment(t_[k - 1], t_[k]);
}

void Preisach::push(double t) {
  t_[n_] = t;
  p_[n_] = p_[n_ - 1] + segment(t_[n_ - 1], t);
  ++n_;
  if (n_ > cap_) merge_smallest();
}

void Preisach::merge_smallest() {
  // Removing two neighbouring corners k, k+1 of the staircase keeps it a staircase (the extrema
  // still alternate and nest); pick the pair whose removal changes the up weight least. The
  // newest corner n_−1 is kept: the running branch starts there.
  int best = 1;
  double best_change = INFINITY;
  for (int k = 1; k + 2 <= n_ - 1; ++k) {
    const double before =
        segment(t_[k - 1], t_[k]) + segment(t_[k], t_[k + 1]) + segment(t_[k + 1], t_[k + 2]);
    const double change = std::abs(segment(t_[k - 1], t_[k + 2]) - before);
    if (change < best_change) {
      best_change = change;
      best = k;
    }
  }
  for (int k = best; k + 2 < n_; ++k)
    t_[k] = t_[k + 2];
  n_ -= 2;
  rebuild_prefix(best);
  ++merges_;
  merge_error_ += 2.0 * hyst_gain_ * best_change;
}

double Preisach::step(double v) {
  if (std::isfinite(v)) v_ = v;
  const double u = std::clamp(v_, -vsat_, vsat_);
  if (u != u_) {
    const int d = u > u_ ? 1 : -1;
    if (d != dir_) {  // a reversal: the last input becomes a corner of the staircase
      push(u_);
      dir_ = d;
    }
    u_ = u;
    // Wipe-out: passing the previous extremum of the same kind erases the loop it closed.
    while (n_ >= 3 && d * (u - t_[n_ - 2]) >= 0.0)
      n_ -= 2;
    if (n_ == 2 && d < 0 && u <= t_[0]) {  // back at the bottom: negative saturation
      n_ = 1;
      dir_ = 1;
    }
  }
  up_ = p_[n_ - 1] + segment(t_[n_ - 1], u_);
  y_ = hyst_gain_ * (2.0 * up_ - 1.0) + rev_gain_ * v_;
  return y_;
}

}  // namespace spmscan
