// inverse.cpp: coefficients, the root solve of the slow path, and the vectorizable block form.
#include "hce/inverse.hpp"

#include "model/param_check.hpp"

#include <algorithm>
#include <cmath>

namespace spmscan {

Result<HceInverse> HceInverse::make(const Loop& loop) {
  const LoopParams& p = loop.params();
  if (p.y_abs) {
    return ParamError{"y_abs", "true", "false for the HCE",
                      "a Bat loop |y| reaches each displacement twice per branch: no inverse"};
  }
  if (p.y_power % 2 == 0) {
    return ParamError{"y_power", std::to_string(p.y_power), "an odd y_power for the HCE",
                      "a Bat loop y = by·sin^k, k even, is not one-to-one: no inverse"};
  }
  HceInverse h;
  h.slow_ = !loop.harmonic_y();
  h.tau_y_ = loop.tilt_y() / p.by;
  h.k_ = p.y_power;
  if (h.slow_) {
    // u(σ) must rise strictly inside (−1, 1) and end at ±1 (odd n) for σ to be unique.
    bool rising = p.n % 2 == 1;
    for (int i = 1; i < 2000 && rising; ++i) {
      const double sg = -1.0 + 2.0 * i / 2000;
      const double du = h.k_ * ipow(sg, h.k_ - 1) + h.tau_y_ * (1.0 - p.n * ipow(sg, p.n - 1));
      rising = du > 0.0 || (sg == 0.0 && h.k_ > 1);
    }
    if (!rising) {
      const bool rot = p.rotation_theta_rad != 0.0;
      return ParamError{rot ? "rotation_theta_rad" : "skew_kappa_rad",
                        check::num(rot ? p.rotation_theta_rad : p.skew_kappa_rad),
                        "a tilt that keeps y rising along each branch (and an odd n)",
                        "y folds over along a branch: a displacement has two drives"};
    }
  }
  h.a_hat_ = loop.corrected().a_hat;
  h.bx_hat_ = loop.corrected().bx_hat;
  h.tilt_ = loop.tilt_x();
  const double d13 = p.dalpha1_rad - p.dalpha3_rad, d23 = p.dalpha2_rad - p.dalpha3_rad;
  h.cos13_ = std::cos(d13);
  h.sin13_ = std::sin(d13);
  h.cos23_ = std::cos(d23);
  h.sin23_ = std::sin(d23);
  h.by_ = p.by;
  h.inv_by_ = 1.0 / p.by;
  h.x0_ = p.x0;
  h.y0_ = p.y0;
  h.m_ = p.m;
  h.n_ = p.n;
  h.split_lo_ = ipow(h.sin13_, p.m);   // C1 = −s·sin(Δα1 − Δα3) at s = −1
  h.split_hi_ = ipow(-h.sin13_, p.m);  // and at s = +1
  return h;
}

const BranchTable& HceInverse::empty_table() {
  static const BranchTable empty;
  return empty;
}

HceInverse HceInverse::from_table(const BranchTable& table) {
  HceInverse h;
  h.tabulated_ = true;
  h.table_ = &table;
  h.y0_ = 0.5 * (table.y_max() + table.y_min());
  h.by_ = 0.5 * (table.y_max() - table.y_min());
  h.inv_by_ = 1.0 / h.by_;
  h.split_lo_ = 0.5 * (table.ascending(-1.0) - table.descending(-1.0));
  h.split_hi_ = 0.5 * (table.ascending(1.0) - table.descending(1.0));
  return h;
}

double HceInverse::solve_sigma(double s) const {
  // Newton on u(σ) − s with the bracket [lo, hi] as a safeguard: u rises strictly (checked at
  // make()), so the root is unique and bisection takes over whenever Newton leaves the bracket.
  double lo = -1.0, hi = 1.0, sg = s;
  for (int it = 0; it < 60; ++it) {
    const double pk = ipow(sg, k_ - 1), pn = ipow(sg, n_ - 1);
    const double f = pk * sg + tau_y_ * (sg - pn * sg) - s;
    if (f == 0.0) break;
    (f > 0.0 ? hi : lo) = sg;
    const double df = k_ * pk + tau_y_ * (1.0 - n_ * pn);
    double next = sg - f / df;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - sg) <= 1e-16) {
      sg = next;
      break;
    }
    sg = next;
  }
  return sg;
}

void HceInverse::drive_unit_block(std::span<const double> s, std::span<const double> dir,
                                  std::span<double> x, std::span<const double> split_weight) const {
  // Passes over chunks that fit in L1: each inner loop is a plain array loop the compiler
  // vectorizes, and performs the same operations in the same order as drive_unit().
  std::size_t total = std::min({s.size(), dir.size(), x.size()});
  if (!split_weight.empty()) total = std::min(total, split_weight.size());
  if (tabulated_) {  // two lookups per sample: scalar, identical to drive_unit()
    for (std::size_t i = 0; i < total; ++i)
      x[i] = table_unit(s[i], dir[i], split_weight.empty() ? 1.0 : split_weight[i]);
    return;
  }
  constexpr std::size_t kChunk = 256;
  alignas(64) double sv[kChunk], c1[kChunk], s2[kChunk], p1[kChunk], p2[kChunk], pn[kChunk];
  for (std::size_t base = 0; base < total; base += kChunk) {
    const std::size_t len = std::min(kChunk, total - base);
    const double* si = s.data() + base;
    const double* di = dir.data() + base;
    if (slow_) {  // root solve per sample: scalar, identical to sigma_of()
      for (std::size_t i = 0; i < len; ++i)
        sv[i] = sigma_of(si[i]);
    } else {  // the clamp alone: a loop the compiler vectorizes
      for (std::size_t i = 0; i < len; ++i)
        sv[i] = si[i] < -1.0 ? -1.0 : (si[i] > 1.0 ? 1.0 : si[i]);
    }
    for (std::size_t i = 0; i < len; ++i) {
      const double ss = sv[i];
      const double r = 1.0 - ss * ss;
      const double c = di[i] * std::sqrt(r > 0.0 ? r : 0.0);
      c1[i] = c * cos13_ - ss * sin13_;
      s2[i] = ss * cos23_ + c * sin23_;
      p1[i] = 1.0;
      p2[i] = 1.0;
      pn[i] = 1.0;
    }
    for (int k = 0; k < m_; ++k)
      for (std::size_t i = 0; i < len; ++i)
        p1[i] *= c1[i];
    for (int k = 0; k < n_; ++k)
      for (std::size_t i = 0; i < len; ++i)
        p2[i] *= s2[i];
    for (int k = 0; k < n_; ++k)
      for (std::size_t i = 0; i < len; ++i)
        pn[i] *= sv[i];
    double* xi = x.data() + base;
    const bool weighted = !split_weight.empty();
    for (std::size_t i = 0; i < len; ++i) {
      const double w = weighted ? split_weight[base + i] : 1.0;
      const double chord = 0.5 * (1.0 - sv[i]) * split_lo_ + 0.5 * (1.0 + sv[i]) * split_hi_;
      xi[i] = a_hat_ * (w * p1[i] + (1.0 - w) * chord) + bx_hat_ * p2[i] + tilt_ * (sv[i] - pn[i]);
    }
  }
}

}  // namespace spmscan
