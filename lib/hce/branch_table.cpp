// branch_table.cpp: tracing a loop's branches, the one-to-one checks, tabulation and its error.
#include "hce/branch_table.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "model/param_check.hpp"

namespace spmscan {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Samples per period along a branch, on top of the corners: fine enough that no extreme of a
// smooth part hides between two of them, coarse enough for a configure-time call.
constexpr int kSamplesPerPeriod = 8192;
// Coordinates equal within this fraction of the loop's range count as equal (plateaus are flat
// to rounding, a smooth extreme one sample away is ~1e-7 of the range off).
constexpr double kFlat = 1e-12;

struct PathPoint {
  double alpha, x, y;
  double dx, dy;  // dx/dα, dy/dα (one-sided at a corner)
  bool corner;
};

std::string where(const PathPoint& p) {
  return "α = " + check::num(p.alpha) + ", x = " + check::num(p.x) + ", y = " + check::num(p.y);
}

}  // namespace

// Builds a BranchTable; a class so that it may fill the table's private cells.
class BranchTableBuilder {
 public:
  explicit BranchTableBuilder(const FamilyCurve& c) : c_(c) {}

  Result<BranchTable> build() {
    const SaturationPoints sat = c_.saturation();
    const double a_lo = sat.lower.alpha;
    double a_hi = a_lo + std::fmod(std::fmod(sat.upper.alpha - a_lo, kTwoPi) + kTwoPi, kTwoPi);
    if (a_hi <= a_lo) a_hi += kTwoPi;
    AlphaPoint lower = sat.lower, upper = sat.upper, lower_next = sat.lower;
    upper.alpha = a_hi;
    lower_next.alpha = a_lo + kTwoPi;
    corners_ = c_.corners();
    asc_.dir = 1.0;
    asc_.name = "ascending";
    desc_.dir = -1.0;
    desc_.name = "descending";
    trace(asc_, lower, upper);
    trace(desc_, upper, lower_next);
    scale();
    for (Branch* b : {&asc_, &desc_}) {
      find_core(*b);
      if (auto e = check(*b); !e.field.empty()) return e;
    }
    // The range both branches span: their cores may end short of each other's levels.
    y_lo_ = std::max(asc_.path[asc_.i0].y, desc_.path[desc_.i1].y);
    y_hi_ = std::min(asc_.path[asc_.i1].y, desc_.path[desc_.i0].y);
    if (!(y_hi_ - y_lo_ > kFlat * y_range_)) {
      return refuse("its branches share no output range between the saturation points");
    }
    BranchTable t;
    t.y_min_ = y_lo_;
    t.y_max_ = y_hi_;
    y0_ = 0.5 * (y_hi_ + y_lo_);
    inv_by_ = 1.0 / (0.5 * (y_hi_ - y_lo_));
    tabulate(asc_, &t.asc_, &t.kinks_);
    tabulate(desc_, &t.desc_, &t.kinks_);
    t.max_error_ = std::max(error(asc_, t.asc_), error(desc_, t.desc_));
    return t;
  }

 private:
  struct Branch {
    double dir = 1.0;
    const char* name = "";
    std::vector<PathPoint> path;
    std::size_t i0 = 0, i1 = 0;  // the core: path[i0 … i1]
  };

  PathPoint point(double alpha, double x, double y, bool corner) const {
    const CurvePoint<Jet> j = c_.jet_at(alpha);
    return {alpha, x, y, j.x.d, j.y.d, corner};
  }

  // The branch from p0 to p1 in α: samples plus every corner between, the corners' own values
  // (both ends of a jump sit at one α, in the family's order). At an end that is a jump, only
  // the corners on this side of the saturation point belong to the branch.
  void trace(Branch& b, const AlphaPoint& p0, const AlphaPoint& p1) const {
    const double a0 = p0.alpha, a1 = p1.alpha;
    const double eps = 1e-12 * kTwoPi;
    double scale = std::max({1.0, std::abs(p0.x), std::abs(p0.y), std::abs(p1.x), std::abs(p1.y)});
    for (const AlphaPoint& q : corners_)
      scale = std::max({scale, std::abs(q.x), std::abs(q.y)});
    auto is = [&](const AlphaPoint& q, const AlphaPoint& p) {
      return std::abs(q.x - p.x) <= kFlat * scale && std::abs(q.y - p.y) <= kFlat * scale;
    };
    // The corners unrolled over the periods around the branch, in the family's order: at a jump
    // where one period meets the next, its end from the earlier period comes first.
    double lo = INFINITY, hi = -INFINITY;
    for (const AlphaPoint& q : corners_)
      lo = std::min(lo, q.alpha), hi = std::max(hi, q.alpha);
    const int k0 = static_cast<int>(std::floor((a0 - hi) / kTwoPi)) - 1;
    const int k1 = static_cast<int>(std::ceil((a1 - lo) / kTwoPi)) + 1;
    std::vector<PathPoint> cs;
    bool after_p0 = false, before_p1 = true;
    for (int k = k0; k <= k1 && !corners_.empty(); ++k) {
      for (const AlphaPoint& q : corners_) {
        const double a = q.alpha + kTwoPi * k;
        if (std::abs(a - a0) <= eps) {
          if (after_p0) cs.push_back(point(a, q.x, q.y, true));
          after_p0 = after_p0 || is(q, p0);
        } else if (std::abs(a - a1) <= eps) {
          before_p1 = before_p1 && !is(q, p1);
          if (before_p1) cs.push_back(point(a, q.x, q.y, true));
        } else if (a > a0 && a < a1) {
          cs.push_back(point(a, q.x, q.y, true));
        }
      }
    }
    std::stable_sort(cs.begin(), cs.end(),
                     [](const PathPoint& u, const PathPoint& v) { return u.alpha < v.alpha; });
    const int n = std::max(16, static_cast<int>(std::ceil(kSamplesPerPeriod * (a1 - a0) / kTwoPi)));
    b.path.push_back(point(a0, p0.x, p0.y, false));
    std::size_t k = 0;
    for (int i = 1; i <= n; ++i) {
      const double a = i == n ? a1 : a0 + (a1 - a0) * i / n;
      for (; k < cs.size() && cs[k].alpha <= a + eps; ++k)
        b.path.push_back(cs[k]);
      if (i == n) break;
      if (std::abs(b.path.back().alpha - a) <= eps) continue;  // a corner stands there
      const CurvePoint<double> q = c_.at(a);
      b.path.push_back(point(a, q.x, q.y, false));
    }
    b.path.push_back(point(a1, p1.x, p1.y, false));
    // Duplicates (a corner at a saturation point) would read as a jump of zero size: drop them.
    auto same = [](const PathPoint& u, const PathPoint& v) {
      return u.alpha == v.alpha && u.x == v.x && u.y == v.y;
    };
    b.path.erase(std::unique(b.path.begin(), b.path.end(), same), b.path.end());
  }

  void scale() {
    double xl = INFINITY, xh = -INFINITY, yl = INFINITY, yh = -INFINITY;
    for (const Branch* b : {&asc_, &desc_}) {
      for (const PathPoint& p : b->path) {
        xl = std::min(xl, p.x), xh = std::max(xh, p.x);
        yl = std::min(yl, p.y), yh = std::max(yh, p.y);
      }
    }
    x_range_ = std::max(xh - xl, 1e-300);
    y_range_ = std::max(yh - yl, 1e-300);
  }

  // The core: from the last point at the branch's starting level (past plateaus and whiskers)
  // to the first point at its closing level after it.
  void find_core(Branch& b) const {
    const double d = b.dir, tol = kFlat * y_range_;
    double lo = INFINITY, hi = -INFINITY;
    for (const PathPoint& p : b.path) {
      lo = std::min(lo, d * p.y);
      hi = std::max(hi, d * p.y);
    }
    b.i0 = 0;
    for (std::size_t i = 0; i < b.path.size(); ++i)
      if (d * b.path[i].y <= lo + tol) b.i0 = i;
    b.i1 = b.i0;
    for (std::size_t i = b.i0; i < b.path.size(); ++i) {
      if (d * b.path[i].y >= hi - tol) {
        b.i1 = i;
        break;
      }
    }
  }

  ParamError refuse(const std::string& reason) const {
    return {"family", c_.info().name,
            "a loop whose branches are one-to-one between the saturation points", reason};
  }

  // x and y strictly monotonic along the core; an empty field when they are.
  ParamError check(const Branch& b) const {
    const double d = b.dir, tx = kFlat * x_range_, ty = kFlat * y_range_;
    const std::string on = std::string(" on the ") + b.name + " branch";
    if (b.i1 <= b.i0) return refuse("the output does not move" + on);
    for (std::size_t k = b.i0; k < b.i1; ++k) {
      const PathPoint& p = b.path[k];
      const PathPoint& q = b.path[k + 1];
      const double dx = d * (q.x - p.x), dy = d * (q.y - p.y), da = q.alpha - p.alpha;
      const std::string span = where(p) + " to y = " + check::num(q.y) + on;
      if (da <= 1e-12 * kTwoPi) {  // both ends of a jump
        if (std::abs(dy) > ty && std::abs(dx) <= tx) {
          return refuse("a vertical segment at " + span +
                        ": the output jumps while the drive stands — no drive holds the output "
                        "in between (a relay)");
        }
        if (std::abs(dx) > tx && std::abs(dy) <= ty) {
          return refuse("a horizontal segment at " + where(p) + " to x = " + check::num(q.x) + on +
                        ": the drive jumps while the output stands");
        }
        if (std::abs(dx) > tx || std::abs(dy) > ty)
          return refuse("the loop jumps at " + span + ": no drive reaches the output between");
        continue;
      }
      if (dy < -ty) return refuse("y folds back at " + where(p) + on + " (not one-to-one)");
      // x may fold back (a Classical loop just past its split point): the drive for each
      // output is still unique, as in the closed form.
      const CurvePoint<Jet> m = c_.jet_at(0.5 * (p.alpha + q.alpha));
      if (m.x.d == 0.0 && dx <= tx && dy > ty) {
        return refuse("a vertical segment from " + span +
                      ": the output moves while the drive stands — no drive holds the output "
                      "in between (a relay)");
      }
      if (m.y.d == 0.0 && dy <= ty && dx > tx) {
        return refuse("a horizontal segment from " + where(p) + " to x = " + check::num(q.x) + on +
                      ": the output stands while the drive moves");
      }
      // A jump the family lists no corner for: far more change than the slopes allow.
      const double sy = std::max({std::abs(p.dy), std::abs(q.dy), std::abs(m.y.d)});
      const double sx = std::max({std::abs(p.dx), std::abs(q.dx), std::abs(m.x.d)});
      if (std::abs(dy) > 8.0 * sy * da + 1e3 * ty) {
        return refuse("y jumps between α = " + check::num(p.alpha) + " and " + check::num(q.alpha) +
                      ", x = " + check::num(p.x) + ", y = " + check::num(p.y) + " to " +
                      check::num(q.y) + on + ": no drive holds the output in between (a relay)");
      }
      if (std::abs(dx) > 8.0 * sx * da + 1e3 * tx) {
        return refuse("x jumps between α = " + check::num(p.alpha) + " and " + check::num(q.alpha) +
                      ", " + where(p) + on + ": the drive jumps while the output stands");
      }
    }
    return {};
  }

  // x where the core of b reaches output y (y within the core's range).
  double x_at(const Branch& b, double y) const {
    const double d = b.dir;
    std::size_t lo = b.i0, hi = b.i1;
    if (d * (y - b.path[lo].y) <= 0.0) return b.path[lo].x;
    if (d * (y - b.path[hi].y) >= 0.0) return b.path[hi].x;
    while (hi - lo > 1) {  // the path rises in d·y along the core: bisect its points
      const std::size_t mid = (lo + hi) / 2;
      (d * (b.path[mid].y - y) < 0.0 ? lo : hi) = mid;
    }
    const PathPoint& p = b.path[lo];
    const PathPoint& q = b.path[hi];
    if (d * (q.y - y) <= 0.0) return q.x;
    double al = p.alpha, ah = q.alpha;
    for (int it = 0; it < 80; ++it) {  // then bisect α between them
      const double am = 0.5 * (al + ah);
      if (am <= al || am >= ah) break;
      (d * (c_.at(am).y - y) < 0.0 ? al : ah) = am;
    }
    return c_.at(0.5 * (al + ah)).x;
  }

  double y_of(double s) const {
    if (s <= -1.0) return y_lo_;
    if (s >= 1.0) return y_hi_;
    return y0_ + s / inv_by_;
  }

  void tabulate(const Branch& b, BranchTable::Cells* cells, int* kinks) const {
    constexpr int n = kBranchCells;
    std::array<double, n + 1> node{};
    for (int j = 0; j <= n; ++j)
      node[static_cast<std::size_t>(j)] = x_at(b, y_of(-1.0 + 2.0 * j / n));
    // The corner inside each cell farthest from the cell's chord becomes its knee.
    std::array<double, n> knee, knee_x, dev{};
    knee.fill(1.0);
    for (std::size_t k = b.i0 + 1; k < b.i1; ++k) {
      const PathPoint& p = b.path[k];
      if (!p.corner || !(p.y > y_lo_ && p.y < y_hi_)) continue;
      const double u = ((p.y - y0_) * inv_by_ + 1.0) * (0.5 * n);
      const int i = std::clamp(static_cast<int>(u), 0, n - 1);
      const double f = u - i;
      if (f < 1e-9 || f > 1.0 - 1e-9) continue;  // on a node: the node holds it
      const auto ui = static_cast<std::size_t>(i);
      const double off = std::abs(p.x - (node[ui] + f * (node[ui + 1] - node[ui])));
      if (off > dev[ui]) {
        dev[ui] = off;
        knee[ui] = f;
        knee_x[ui] = p.x;
      }
    }
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
      BranchTable::Cell& c = (*cells)[i];
      c.lo_c = node[i];
      c.lo_k = node[i + 1] - node[i];
      c.hi_c = c.lo_c;
      c.hi_k = c.lo_k;
      if (knee[i] < 1.0) {
        c.knee = knee[i];
        c.lo_k = (knee_x[i] - node[i]) / knee[i];
        c.hi_k = (node[i + 1] - knee_x[i]) / (1.0 - knee[i]);
        c.hi_c = knee_x[i] - c.hi_k * knee[i];
        ++*kinks;
      }
    }
  }

  // The largest |table − exact| at the quarter points of every cell and at every corner.
  double error(const Branch& b, const BranchTable::Cells& cells) const {
    double e = 0.0;
    auto at = [&](double s) {
      e = std::max(e, std::abs(BranchTable::lookup(cells, s) - x_at(b, y_of(s))));
    };
    for (int i = 0; i < kBranchCells; ++i)
      for (double f : {0.25, 0.5, 0.75})
        at(-1.0 + 2.0 * (i + f) / kBranchCells);
    for (std::size_t k = b.i0; k <= b.i1; ++k)
      if (b.path[k].corner && b.path[k].y >= y_lo_ && b.path[k].y <= y_hi_)
        at(std::clamp((b.path[k].y - y0_) * inv_by_, -1.0, 1.0));
    return e;
  }

  const FamilyCurve& c_;
  std::vector<AlphaPoint> corners_;
  Branch asc_, desc_;
  double x_range_ = 1, y_range_ = 1;
  double y_lo_ = -1, y_hi_ = 1, y0_ = 0, inv_by_ = 1;
};

Result<BranchTable> BranchTable::make(const FamilyCurve& c) {
  return BranchTableBuilder(c).build();
}

}  // namespace spmscan
