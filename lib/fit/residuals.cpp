// residuals.cpp: x(α) of the fit model, its monotone pieces, and the residuals in y and in x.
#include "fit/residuals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <utility>

#include "model/jet.hpp"

namespace spmscan::fit_detail {

namespace {

constexpr double kPi = std::numbers::pi;
// Grid intervals per cycle (2π of α): they bracket the extrema of x(α), a trigonometric
// polynomial of degree ≤ max(m, n) — a few extrema at most for the powers a fit uses.
constexpr int kGrid = 128;
constexpr int kMaxNodes = 2 * kGrid + 2;
// The cycle is tabulated from the lower saturation point, α = −π/2.
constexpr double kCycleStart = -kPi / 2;
// A slope below this fraction of the cycle's largest counts as zero (rounding at a flat turn).
constexpr double kFlatSlope = 1e-12;
// Smallest |dx/dα| at a root for the implicit-function derivative; below it the root sits on
// an extremum, where y does not move with x to first order.
constexpr double kMinSlope = 1e-12;
// Below this |cos α| the residual in x no longer follows y (a saturation point).
constexpr double kMinCos = 1e-9;
// Below this (2020:23) denominator the corrected parameters do not exist.
constexpr double kMinDenominator = 1e-9;

// One cycle of x(α) cut into monotone pieces at its extrema, nodes in increasing α.
struct CycleTable {
  std::array<double, kMaxNodes> alpha{}, x{}, dx{};  // α, x(α), dx/dα at the nodes
  std::array<int, kMaxNodes> bound{};  // node index where each piece starts; bound[pieces] = end
  int nodes = 0, pieces = 0;
  int argmin = 0, argmax = 0;
};

// The extremum of x between a and b, where dx/dα changes sign: bisection on dx/dα.
double slope_zero(const LoopCoeffs& k, double a, double b, double da) {
  for (int it = 0; it < 80 && b - a > 4.0 * std::numeric_limits<double>::epsilon(); ++it) {
    const double c = 0.5 * (a + b);
    double x, d;
    k.x_dx(c, x, d);
    if ((d > 0.0) == (da > 0.0)) {
      a = c;
      da = d;
    } else {
      b = c;
    }
  }
  return 0.5 * (a + b);
}

CycleTable build_table(const LoopCoeffs& k) {
  CycleTable t;
  std::array<double, kGrid + 1> ga{}, gx{}, gd{};
  std::array<int, kGrid + 1> gnode{};
  double slope_max = 0.0;
  for (int i = 0; i <= kGrid; ++i) {
    ga[i] = i == kGrid ? kCycleStart + 2.0 * kPi : kCycleStart + 2.0 * kPi * i / kGrid;
    k.x_dx(ga[i], gx[i], gd[i]);
    slope_max = std::max(slope_max, std::abs(gd[i]));
  }
  const double flat = kFlatSlope * slope_max;
  auto add = [&t](double a, double x, double d) {
    t.alpha[t.nodes] = a;
    t.x[t.nodes] = x;
    t.dx[t.nodes] = d;
    return t.nodes++;
  };
  t.bound[t.pieces++] = 0;
  gnode[0] = add(ga[0], gx[0], gd[0]);
  int last = std::abs(gd[0]) > flat ? 0 : -1;  // last grid point with a clear slope sign
  for (int i = 1; i <= kGrid; ++i) {
    const bool clear = std::abs(gd[i]) > flat;
    if (clear && last >= 0 && (gd[i] > 0.0) != (gd[last] > 0.0)) {
      if (last == i - 1) {
        const double e = slope_zero(k, ga[last], ga[i], gd[last]);
        double xe, de;
        k.x_dx(e, xe, de);
        if (e > ga[last] && e < ga[i]) t.bound[t.pieces++] = add(e, xe, 0.0);
      } else {  // flat grid points between: the extremum is at the middle one
        t.bound[t.pieces++] = gnode[(last + i) / 2];
      }
    }
    gnode[i] = add(ga[i], gx[i], gd[i]);
    if (clear) last = i;
  }
  t.bound[t.pieces] = t.nodes - 1;
  for (int j = 0; j < t.nodes; ++j) {
    if (t.x[j] < t.x[t.argmin]) t.argmin = j;
    if (t.x[j] > t.x[t.argmax]) t.argmax = j;
  }
  return t;
}

// Root of x(α) = xt in cell c of the table, where x − xt changes sign: Newton from the cubic
// Hermite inverse interpolation of α(x) (the slopes at the nodes), kept inside the shrinking
// bracket (bisection when a step leaves it).
double cell_root(const LoopCoeffs& k, const CycleTable& t, int c, double xt) {
  double aL = t.alpha[c], aR = t.alpha[c + 1];
  double fL = t.x[c] - xt;
  const double fR = t.x[c + 1] - xt;
  if (fL == 0.0) return aL;
  if (fR == 0.0) return aR;
  const double h = aR - aL, dxc = t.x[c + 1] - t.x[c];
  const double u = -fL / dxc;  // position of xt in the cell, 0 … 1
  // Slopes of the normalized α(x) at both ends; an end at an extremum (slope 0) falls back to
  // the linear start.
  const double mL = dxc / (h * t.dx[c]), mR = dxc / (h * t.dx[c + 1]);
  double w = u;
  if (mL > 0.0 && mL < 4.0 && mR > 0.0 && mR < 4.0) {
    const double u2 = u * u, u3 = u2 * u;
    w = (-2.0 * u3 + 3.0 * u2) + mL * (u3 - 2.0 * u2 + u) + mR * (u3 - u2);
  }
  double a = aL + h * std::clamp(w, 0.0, 1.0);
  for (int it = 0; it < 60; ++it) {
    double x, d;
    k.x_dx(a, x, d);
    const double f = x - xt;
    if (f == 0.0) return a;
    if ((f < 0.0) == (fL < 0.0)) {
      aL = a;
      fL = f;
    } else {
      aR = a;
    }
    double next = a - f / d;
    if (!(next > aL && next < aR)) next = 0.5 * (aL + aR);
    if (std::abs(next - a) <= 1e-15 * std::max(1.0, std::abs(a))) return next;
    a = next;
  }
  return a;
}

// The four anchor residuals and their Jacobian rows, from row `row` on.
void anchor_rows(const LoopCoeffs& k, const Anchors& an, Eigen::Ref<Eigen::VectorXd> r,
                 Eigen::MatrixXd* jac, Eigen::Index row, const CycleTable& t) {
  if (an.size() == 0) return;
  const double amin = t.alpha[t.argmin], amax = t.alpha[t.argmax];
  double xmin, xmax, d;
  k.x_dx(amin, xmin, d);
  k.x_dx(amax, xmax, d);
  const auto& w = an.weight;
  r[row + 0] = w[0] * (xmax - an.x_top);
  r[row + 1] = w[1] * (xmin - an.x_bottom);
  r[row + 2] = w[2] * (k.y0 + k.by - an.y_top);
  r[row + 3] = w[3] * (k.y0 - k.by - an.y_bottom);
  if (!jac) return;
  // At an extremum dx/dα = 0, so its value moves with p as ∂x/∂p at fixed α (envelope theorem).
  double dmax[kParamCount], dmin[kParamCount];
  k.x_partials(std::sin(amax), std::cos(amax), dmax);
  k.x_partials(std::sin(amin), std::cos(amin), dmin);
  for (int q = 0; q < kParamCount; ++q) {
    (*jac)(row + 0, q) = w[0] * dmax[q];
    (*jac)(row + 1, q) = w[1] * dmin[q];
  }
  (*jac)(row + 2, kBy) = w[2];
  (*jac)(row + 2, kY0) = w[2];
  (*jac)(row + 3, kBy) = -w[3];
  (*jac)(row + 3, kY0) = w[3];
}

// How the model point of a data point was found.
enum class Match : std::uint8_t {
  kRoot,    // a root of x(α) = xi
  kEnd,     // the end of a piece xi overshoots by less than `hook` (an inner turn of x)
  kBeyond,  // xi lies beyond the loop's x range: its nearest x extreme
};

// The model point for (xi, yi): among the roots of x(α) = xi on the pieces where x moves in the
// direction `rising` (and on the pieces of either direction that span less than `hook` in x),
// the one whose y is nearest yi. The inner ends of those pieces that xi overshoots by less than
// `hook` compete too, so that y_model stays continuous when a turn of x(α) moves past xi.
std::pair<double, Match> solve_point(const LoopCoeffs& k, const CycleTable& t, bool rising,
                                     double hook, double xi, double yi) {
  double best_alpha = 0.0, best_dist = std::numeric_limits<double>::infinity();
  Match best = Match::kBeyond;
  auto offer = [&](double a, Match how) {
    const double dist = std::abs(k.by * std::sin(a) + k.y0 - yi);
    if (dist < best_dist) {
      best_dist = dist;
      best_alpha = a;
      best = how;
    }
  };
  for (int j = 0; j < t.pieces; ++j) {
    const int b0 = t.bound[j], b1 = t.bound[j + 1];
    if (b1 <= b0) continue;
    const bool up = t.x[b1] >= t.x[b0];
    // A piece of the other direction counts only when it is a hook too small for the data's
    // reversal detection to have seen (e.g. x(α) near the split point of a Classical loop).
    if (up != rising && std::abs(t.x[b1] - t.x[b0]) >= hook) continue;
    const int i_lo = up ? b0 : b1, i_hi = up ? b1 : b0;
    const double lo = t.x[i_lo], hi = t.x[i_hi];
    if (!(xi >= lo && xi <= hi)) {
      // Overshoot of an inner end (a turn of x(α), not the wrap of the cycle at node 0).
      const int e = xi > hi ? i_hi : i_lo;
      if (e != 0 && e != t.nodes - 1 && std::abs(xi - t.x[e]) < hook)
        offer(t.alpha[e], Match::kEnd);
      continue;
    }
    // The cell [c, c + 1] of the monotone piece that holds xi: binary search.
    int c0 = b0, c1 = b1;
    while (c1 - c0 > 1) {
      const int mid = (c0 + c1) / 2;
      if ((t.x[mid] < xi) == up || t.x[mid] == xi) {
        c0 = mid;
      } else {
        c1 = mid;
      }
    }
    offer(cell_root(k, t, c0, xi), Match::kRoot);
  }
  if (best_dist == std::numeric_limits<double>::infinity()) {
    best_alpha = t.alpha[xi > t.x[t.argmax] ? t.argmax : t.argmin];
    best = Match::kBeyond;
  }
  return {best_alpha, best};
}

}  // namespace

LoopCoeffs LoopCoeffs::make(const Theta& p, int m, int n) {
  LoopCoeffs k;
  k.m = m;
  k.n = n;
  k.t = p[kT];
  k.x0 = p[kX0];
  k.by = p[kBy];
  k.y0 = p[kY0];
  k.c1 = std::cos(p[kD1]);
  k.s1 = std::sin(p[kD1]);
  k.c2 = std::cos(p[kD2]);
  k.s2 = std::sin(p[kD2]);
  // (2020:23) with Δα3 = 0: P = sin^m Δα1, Q = cos^m Δα1, R = sin^n Δα2, T = cos^n Δα2.
  const double P = ipow(k.s1, m), Q = ipow(k.c1, m), R = ipow(k.s2, n), T = ipow(k.c2, n);
  const double dP = m * ipow(k.s1, m - 1) * k.c1, dQ = -m * ipow(k.c1, m - 1) * k.s1;
  const double dR = n * ipow(k.s2, n - 1) * k.c2, dT = -n * ipow(k.c2, n - 1) * k.s2;
  const double den = P * R + Q * T;
  if (!(std::abs(den) >= kMinDenominator)) return k;
  const double a = p[kA], bx = p[kBx];
  k.a_hat = (a * T - bx * R) / den;
  k.bx_hat = (a * P + bx * Q) / den;
  const double den_d1 = dP * R + dQ * T, den_d2 = P * dR + Q * dT;
  k.ah_a = T / den;
  k.ah_bx = -R / den;
  k.ah_d1 = -k.a_hat * den_d1 / den;
  k.ah_d2 = ((a * dT - bx * dR) - k.a_hat * den_d2) / den;
  k.bh_a = P / den;
  k.bh_bx = Q / den;
  k.bh_d1 = ((a * dP + bx * dQ) - k.bx_hat * den_d1) / den;
  k.bh_d2 = -k.bx_hat * den_d2 / den;
  k.ok = std::isfinite(k.a_hat) && std::isfinite(k.bx_hat);
  return k;
}

void LoopCoeffs::x_dx(double sa, double ca, double& x, double& dx) const {
  const double C = ca * c1 - sa * s1;   // cos(α + Δα1)
  const double Cs = sa * c1 + ca * s1;  // sin(α + Δα1)
  const double S = sa * c2 + ca * s2;   // sin(α + Δα2)
  const double Sc = ca * c2 - sa * s2;  // cos(α + Δα2)
  const double Cm1 = ipow(C, m - 1), Sn1 = ipow(S, n - 1), sn1 = ipow(sa, n - 1);
  x = a_hat * Cm1 * C + bx_hat * Sn1 * S + t * (sa - sn1 * sa) + x0;
  dx = -a_hat * m * Cm1 * Cs + bx_hat * n * Sn1 * Sc + t * (ca - n * sn1 * ca);
}

void LoopCoeffs::x_partials(double sa, double ca, double* d) const {
  const double C = ca * c1 - sa * s1, Cs = sa * c1 + ca * s1;
  const double S = sa * c2 + ca * s2, Sc = ca * c2 - sa * s2;
  const double Cm1 = ipow(C, m - 1), Sn1 = ipow(S, n - 1);
  const double Cm = Cm1 * C, Sn = Sn1 * S;
  d[kA] = ah_a * Cm + bh_a * Sn;
  d[kBx] = ah_bx * Cm + bh_bx * Sn;
  d[kBy] = 0.0;
  d[kD1] = ah_d1 * Cm + bh_d1 * Sn - a_hat * m * Cm1 * Cs;
  d[kD2] = ah_d2 * Cm + bh_d2 * Sn + bx_hat * n * Sn1 * Sc;
  d[kT] = sa - ipow(sa, n);
  d[kX0] = 1.0;
  d[kY0] = 0.0;
}

double LoopCoeffs::slope_partials(double sa, double ca, double* d) const {
  const double C = ca * c1 - sa * s1, Cs = sa * c1 + ca * s1;
  const double S = sa * c2 + ca * s2, Sc = ca * c2 - sa * s2;
  // d/dα and d/dΔα of C^(m−1)·Cs and S^(n−1)·Sc (∂C = −Cs, ∂Cs = C, ∂S = Sc, ∂Sc = −S).
  const double Cm1 = ipow(C, m - 1), Sn1 = ipow(S, n - 1);
  const double dC = ipow(C, m) - (m - 1) * ipow(C, m - 2) * Cs * Cs;  // d(C^(m−1)·Cs)
  const double dS = (n - 1) * ipow(S, n - 2) * Sc * Sc - ipow(S, n);  // d(S^(n−1)·Sc)
  const double sn1 = ipow(sa, n - 1);
  const double kernel2 = -sa - n * (n - 1) * ipow(sa, n - 2) * ca * ca + n * sn1 * sa;
  d[kA] = -ah_a * m * Cm1 * Cs + bh_a * n * Sn1 * Sc;
  d[kBx] = -ah_bx * m * Cm1 * Cs + bh_bx * n * Sn1 * Sc;
  d[kBy] = 0.0;
  d[kD1] = -ah_d1 * m * Cm1 * Cs + bh_d1 * n * Sn1 * Sc - a_hat * m * dC;
  d[kD2] = -ah_d2 * m * Cm1 * Cs + bh_d2 * n * Sn1 * Sc + bx_hat * n * dS;
  d[kT] = ca - n * sn1 * ca;
  d[kX0] = 0.0;
  d[kY0] = 0.0;
  return -a_hat * m * dC + bx_hat * n * dS + t * kernel2;
}

LoopParams to_loop_params(const Theta& p, int m, int n) {
  LoopParams lp;
  lp.a = p[kA];
  lp.bx = p[kBx];
  lp.by = p[kBy];
  lp.m = m;
  lp.n = n;
  lp.dalpha1_rad = p[kD1];
  lp.dalpha2_rad = p[kD2];
  lp.dalpha3_rad = 0.0;
  lp.skew_theta_rad = p[kT] == 0.0 ? 0.0 : std::atan(p[kT] / p[kBy]);
  lp.x0 = p[kX0];
  lp.y0 = p[kY0];
  return lp;
}

Theta from_loop_params(const LoopParams& lp) {
  Theta p{};
  p[kA] = lp.a;
  p[kBx] = lp.bx;
  p[kBy] = lp.by;
  p[kD1] = lp.dalpha1_rad - lp.dalpha3_rad;
  p[kD2] = lp.dalpha2_rad - lp.dalpha3_rad;
  p[kT] = lp.by * std::tan(lp.skew_theta_rad);
  p[kX0] = lp.x0;
  p[kY0] = lp.y0;
  return p;
}

YResiduals::YResiduals(std::span<const double> x, std::span<const double> y,
                       std::span<const std::int8_t> dir, int m, int n, const Anchors& anchors,
                       double hook)
    : x_(x), y_(y), dir_(dir), m_(m), n_(n), anchors_(anchors), hook_(hook) {}

bool YResiduals::eval(const Theta& p, Eigen::Ref<Eigen::VectorXd> r, Eigen::MatrixXd* jac) const {
  const LoopCoeffs k = LoopCoeffs::make(p, m_, n_);
  if (!k.ok || !(p[kBy] > 0.0)) return false;
  const CycleTable t = build_table(k);
  if (jac) jac->setZero(static_cast<Eigen::Index>(size()), kParamCount);
  // Levenberg–Marquardt asks for the Jacobian where it last evaluated the residuals: the roots
  // of that evaluation are reused.
  const bool reuse = cached_ && p == cached_p_;
  if (!reuse) {
    alpha_.resize(x_.size());
    match_.resize(x_.size());
    clamped_ = 0;
  }
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const double xi = x_[i], yi = y_[i];
    double best_alpha = alpha_[i];
    auto how = static_cast<Match>(match_[i]);
    if (!reuse) std::tie(best_alpha, how) = solve_point(k, t, dir_[i] > 0, hook_, xi, yi);
    alpha_[i] = best_alpha;
    match_[i] = static_cast<std::uint8_t>(how);
    if (how == Match::kBeyond && !reuse) ++clamped_;
    const double sa = std::sin(best_alpha);
    r[static_cast<Eigen::Index>(i)] = k.by * sa + k.y0 - yi;
    if (jac) {
      const auto row = static_cast<Eigen::Index>(i);
      (*jac)(row, kBy) = sa;
      (*jac)(row, kY0) = 1.0;
      const double ca = std::cos(best_alpha);
      double x, dx, dp[kParamCount];
      k.x_dx(sa, ca, x, dx);
      if (how == Match::kRoot && std::abs(dx) > kMinSlope) {
        // α moves so that x(α) = xi holds: dα/dp = −(∂x/∂p)/(dx/dα).
        k.x_partials(sa, ca, dp);
        const double g = -k.by * ca / dx;  // dy/dx along the branch
        for (int q : {kA, kBx, kD1, kD2, kT, kX0})
          (*jac)(row, q) = g * dp[q];
      } else if (how != Match::kRoot) {
        // The point sits on an extremum of x(α), which moves so that dx/dα = 0 holds there.
        const double d2 = k.slope_partials(sa, ca, dp);
        if (std::abs(d2) > kMinSlope) {
          for (int q : {kA, kBx, kD1, kD2, kT, kX0})
            (*jac)(row, q) = -k.by * ca * dp[q] / d2;
        }
      }
    }
  }
  cached_ = true;
  cached_p_ = p;
  anchor_rows(k, anchors_, r, jac, static_cast<Eigen::Index>(x_.size()), t);
  return true;
}

XResiduals::XResiduals(std::span<const double> x, std::span<const double> y,
                       std::span<const std::int8_t> dir, std::span<const std::size_t> use, int m,
                       int n, const Anchors& anchors)
    : x_(x), y_(y), dir_(dir), use_(use), m_(m), n_(n), anchors_(anchors) {}

bool XResiduals::eval(const Theta& p, Eigen::Ref<Eigen::VectorXd> r, Eigen::MatrixXd* jac) const {
  const LoopCoeffs k = LoopCoeffs::make(p, m_, n_);
  if (!k.ok || !(p[kBy] > 0.0)) return false;
  const double inv_by = 1.0 / p[kBy];
  if (jac) jac->setZero(static_cast<Eigen::Index>(size()), kParamCount);
  for (std::size_t j = 0; j < use_.size(); ++j) {
    const std::size_t i = use_[j];
    const double s_raw = (y_[i] - p[kY0]) * inv_by;
    const bool inside = s_raw > -1.0 && s_raw < 1.0;
    const double s = s_raw < -1.0 ? -1.0 : (s_raw > 1.0 ? 1.0 : s_raw);
    const double c = (dir_[i] > 0 ? 1.0 : -1.0) * std::sqrt(std::max(0.0, 1.0 - s * s));
    double x, dx;
    k.x_dx(s, c, x, dx);
    const auto row = static_cast<Eigen::Index>(j);
    r[row] = x - x_[i];
    if (jac) {
      double dp[kParamCount];
      k.x_partials(s, c, dp);
      for (int q : {kA, kBx, kD1, kD2, kT, kX0})
        (*jac)(row, q) = dp[q];
      if (inside && std::abs(c) > kMinCos) {
        const double dx_ds = dx / c;  // ds = cos α · dα along the branch
        (*jac)(row, kBy) = -dx_ds * s * inv_by;
        (*jac)(row, kY0) = -dx_ds * inv_by;
      }
    }
  }
  if (anchors_.size() > 0) {
    anchor_rows(k, anchors_, r, jac, static_cast<Eigen::Index>(use_.size()), build_table(k));
  }
  return true;
}

}  // namespace spmscan::fit_detail
