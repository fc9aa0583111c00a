// characteristic.cpp: roots of x(α) = x on one branch by monotone pieces and Brent's method.
#include "model/characteristic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "model/brent.hpp"

namespace spmscan {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// Grid intervals per branch (π of α). The grid only brackets the extrema of x(α); roots are
// then bracketed by the monotone pieces between them, so two roots closer than one grid step
// (x just below a maximum, e.g. m = 1 near saturation) are still both found.
constexpr int kGrid = 96;
// |dx/dα| below this fraction of its largest grid value counts as zero: rounding noise at a
// saturation point (where x' = 0 exactly in theory) must not create spurious extrema.
constexpr double kFlatSlope = 1e-10;
// x within this many ε of x's magnitude of a piece end is a root there (exact and touching zeros).
constexpr double kTouchUlps = 64.0;
// Roots closer than this in α are one root (a touching zero reported from both sides).
constexpr double kSameRoot = 1e-9;

// A branch cut into pieces on which x(α) is monotone: the branch ends and every extremum of x.
struct BranchPieces {
  std::array<double, kGrid + 2> alpha{};  // breakpoints, increasing
  std::array<double, kGrid + 2> x{};      // x at the breakpoints
  int count = 0;
  int argmin = 0, argmax = 0;  // breakpoints of the branch's lowest and highest x
  double x_tol = 0.0;          // x closer than this to a breakpoint's x is a root there
};

BranchPieces monotone_pieces(const Curve& c, Branch b) {
  BranchPieces bp;
  const double start = c.branch_start(b);
  const double h = kPi / kGrid;
  std::array<double, kGrid + 1> ga{}, gx{}, gd{};
  double slope_max = 0.0;
  for (int i = 0; i <= kGrid; ++i) {
    ga[i] = i == kGrid ? start + kPi : start + i * h;
    const CurvePoint<Jet> j = c.jet_at(ga[i]);
    gx[i] = j.x.v;
    gd[i] = j.x.d;
    slope_max = std::max(slope_max, std::abs(gd[i]));
  }
  const double flat = kFlatSlope * slope_max;
  auto add = [&bp](double alpha, double x) {
    if (bp.count > 0 && !(alpha > bp.alpha[bp.count - 1])) return;
    bp.alpha[bp.count] = alpha;
    bp.x[bp.count] = x;
    ++bp.count;
  };
  add(ga[0], gx[0]);
  // An extremum lies wherever the slope changes sign between two grid points (slopes treated
  // as zero are skipped, so a zero slope exactly at a grid point is bracketed from both sides).
  int last = -1;
  for (int i = 0; i <= kGrid; ++i) {
    if (std::abs(gd[i]) <= flat) continue;
    if (last >= 0 && (gd[i] > 0.0) != (gd[last] > 0.0)) {
      const auto slope = [&c](double al) { return c.jet_at(al).x.d; };
      const double e = brent_root(slope, ga[last], ga[i], gd[last], gd[i]);
      if (e > ga[0] && e < ga[kGrid]) add(e, c.at(e).x);
    }
    last = i;
  }
  add(ga[kGrid], gx[kGrid]);  // extrema are strictly inside, so the end is always added
  double scale = 0.0;
  for (int k = 0; k < bp.count; ++k) {
    if (bp.x[k] < bp.x[bp.argmin]) bp.argmin = k;
    if (bp.x[k] > bp.x[bp.argmax]) bp.argmax = k;
    scale = std::max(scale, std::abs(bp.x[k]));
  }
  bp.x_tol = kTouchUlps * kEps * std::max(scale, std::numeric_limits<double>::min());
  return bp;
}

// Every root of x(α) = x on the pieces: at most one inside each monotone piece.
BranchRoots solve(const Curve& c, const BranchPieces& bp, double x) {
  BranchRoots r;
  auto add = [&](double alpha) {
    if (r.count >= kMaxBranchRoots) return;
    if (r.count > 0 && alpha - r.roots[r.count - 1].alpha <= kSameRoot) return;
    r.roots[r.count++] = {alpha, c.at(alpha).y};
  };
  if (!std::isfinite(x)) return r;
  const auto f = [&c, x](double al) { return c.at(al).x - x; };
  for (int k = 0; k < bp.count; ++k) {
    const double lo = bp.x[k] - x;
    if (std::abs(lo) <= bp.x_tol) {
      add(bp.alpha[k]);  // exact or touching zero at a branch end or extremum
      continue;
    }
    if (k + 1 == bp.count) break;
    const double hi = bp.x[k + 1] - x;
    if (std::abs(hi) <= bp.x_tol) continue;  // the next breakpoint takes it
    if ((lo < 0.0) != (hi < 0.0)) add(brent_root(f, bp.alpha[k], bp.alpha[k + 1], lo, hi));
  }
  return r;
}

// The clamped value outside the branch's x range; NaN input is clamped like −∞.
BranchValue clamped(const Curve& c, const BranchPieces& bp, double x) {
  const bool above = x > bp.x[bp.argmax];
  const double alpha = bp.alpha[above ? bp.argmax : bp.argmin];
  return {c.at(alpha).y, alpha, above ? BranchStatus::kAboveRange : BranchStatus::kBelowRange, 0};
}

// Distance of two α on the circle, so a hint from a previous period still matches.
double circle_distance(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * kPi));
}

}  // namespace

BranchRoots branch_roots(const Curve& c, Branch b, double x) {
  return solve(c, monotone_pieces(c, b), x);
}

BranchValue branch_y(const Curve& c, Branch b, double x) {
  const BranchPieces bp = monotone_pieces(c, b);
  const BranchRoots r = solve(c, bp, x);
  if (r.count == 0) return clamped(c, bp, x);
  return {r.roots[0].y, r.roots[0].alpha, BranchStatus::kOk, r.count};
}

BranchValue branch_y_near(const Curve& c, Branch b, double x, double alpha_hint) {
  const BranchPieces bp = monotone_pieces(c, b);
  const BranchRoots r = solve(c, bp, x);
  if (r.count == 0) return clamped(c, bp, x);
  int best = 0;
  if (std::isfinite(alpha_hint)) {
    for (int k = 1; k < r.count; ++k) {
      if (circle_distance(r.roots[k].alpha, alpha_hint) <
          circle_distance(r.roots[best].alpha, alpha_hint)) {
        best = k;
      }
    }
  }
  return {r.roots[best].y, r.roots[best].alpha, BranchStatus::kOk, r.count};
}

}  // namespace spmscan
