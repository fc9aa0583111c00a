// drift.cpp: the user's drift table, the sum of the drift components and its saturation.
#include "scan/drift.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "model/param_check.hpp"

namespace spmscan {
namespace {

using check::bad;
using check::num;
using check::within;

constexpr double kMaxVelocity = UserDriftConfig::kMaxVelocityNmS;
constexpr std::size_t kMaxKnots = UserDriftConfig::kMaxKnots;

AxisNm sum(const AxisNm& a, const AxisNm& b) {
  return {a.x + b.x, a.y + b.y};
}

// Saturates r into [lo, hi] (which holds 0); *hit tells whether it had to. A NaN sum, which
// validated components cannot make, compensates nothing and is flagged.
double saturate(double r, double lo, double hi, bool* hit) {
  if (std::isnan(r)) {
    *hit = true;
    return 0.0;
  }
  const double s = std::min(std::max(r, lo), hi);
  *hit = s != r;
  return s;
}

}  // namespace

Result<UserDrift> UserDrift::make(const UserDriftConfig& c) {
  if (!within(c.velocity_nm_s.x, -kMaxVelocity, kMaxVelocity))
    return bad("velocity_nm_s.x", c.velocity_nm_s.x, "−1e4 … 1e4 nm/s");
  if (!within(c.velocity_nm_s.y, -kMaxVelocity, kMaxVelocity))
    return bad("velocity_nm_s.y", c.velocity_nm_s.y, "−1e4 … 1e4 nm/s");
  if (c.table.size() > kMaxKnots) {
    return ParamError{"table",
                      std::to_string(c.table.size()) + " knots",
                      "at most " + std::to_string(kMaxKnots) + " knots",
                      {}};
  }
  for (std::size_t i = 0; i < c.table.size(); ++i) {
    const DriftKnot& k = c.table[i];
    const std::string at = "table[" + std::to_string(i) + "]";
    if (!within(k.t_s, 0.0, UserDriftConfig::kMaxTimeS))
      return bad(at + ".t_s", k.t_s, "0 … 1e9 s");
    if (i > 0 && !(k.t_s > c.table[i - 1].t_s)) {
      return bad(at + ".t_s", k.t_s, "> " + num(c.table[i - 1].t_s) + " s",
                 "knot times must increase strictly");
    }
    if (!within(k.offset.x, -kMaxNm, kMaxNm))
      return bad(at + ".offset.x", k.offset.x, "−1e9 … 1e9 nm");
    if (!within(k.offset.y, -kMaxNm, kMaxNm))
      return bad(at + ".offset.y", k.offset.y, "−1e9 … 1e9 nm");
  }
  UserDrift d;
  d.velocity_ = c.velocity_nm_s;
  d.knots_ = c.table;
  if (d.knots_.empty()) d.knots_.push_back(DriftKnot{});
  return d;
}

AxisNm UserDrift::at(double t_s) const {
  const DriftKnot& first = knots_.front();
  const DriftKnot& last = knots_.back();
  if (!(t_s > first.t_s)) return first.offset;  // NaN holds the first offset too
  if (t_s >= last.t_s) {
    const double dt = t_s - last.t_s;
    return {last.offset.x + velocity_.x * dt, last.offset.y + velocity_.y * dt};
  }
  // first.t_s < t_s < last.t_s: a segment [k−1, k] with knots_[k].t_s > t_s exists.
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t_s,
                                   [](double t, const DriftKnot& k) { return t < k.t_s; });
  const DriftKnot& b = *it;
  const DriftKnot& a = *(it - 1);
  const double f = (t_s - a.t_s) / (b.t_s - a.t_s);
  return {a.offset.x + (b.offset.x - a.offset.x) * f, a.offset.y + (b.offset.y - a.offset.y) * f};
}

int DriftLimiter::axis_outside(const DriftLimitsConfig& c, const AxisBox& w) {
  auto fits = [&c](double lo, double hi, double box_lo, double box_hi) {
    return box_lo >= lo + c.margin_nm && box_hi <= hi - c.margin_nm;
  };
  if (!fits(c.x_min_nm, c.x_max_nm, w.x_min, w.x_max)) return 0;
  if (!fits(c.y_min_nm, c.y_max_nm, w.y_min, w.y_max)) return 1;
  return -1;
}

Result<DriftLimiter> DriftLimiter::make(const DriftLimitsConfig& c, const AxisBox& window) {
  const struct {
    const char* axis;
    double min, max, box_min, box_max;
  } axes[] = {{"x", c.x_min_nm, c.x_max_nm, window.x_min, window.x_max},
              {"y", c.y_min_nm, c.y_max_nm, window.y_min, window.y_max}};
  for (const auto& a : axes) {
    const std::string ax = a.axis;
    if (!within(a.min, -kMaxNm, kMaxNm)) return bad(ax + "_min_nm", a.min, "−1e9 … 1e9 nm");
    if (!within(a.max, -kMaxNm, kMaxNm)) return bad(ax + "_max_nm", a.max, "−1e9 … 1e9 nm");
    if (!(a.max > a.min))
      return bad(ax + "_max_nm", a.max, "> " + ax + "_min_nm = " + num(a.min) + " nm");
  }
  const double narrowest = std::min(c.x_max_nm - c.x_min_nm, c.y_max_nm - c.y_min_nm);
  if (!(c.margin_nm >= 0.0 && 2.0 * c.margin_nm < narrowest)) {
    return bad("margin_nm", c.margin_nm, "0 ≤ margin_nm < " + num(0.5 * narrowest) + " nm",
               "half the narrowest axis range");
  }
  DriftLimiter l;
  double* lo[] = {&l.lo_.x, &l.lo_.y};
  double* hi[] = {&l.hi_.x, &l.hi_.y};
  const int outside = axis_outside(c, window);
  for (int i = 0; i < 2; ++i) {
    const auto& a = axes[i];
    const double allowed_min = a.min + c.margin_nm, allowed_max = a.max - c.margin_nm;
    if (i == outside) {
      return ParamError{
          std::string("window.") + a.axis, "[" + num(a.box_min) + ", " + num(a.box_max) + "] nm",
          "targets inside [" + num(allowed_min) + ", " + num(allowed_max) +
              "] nm (the axis range minus margin_nm)",
          "the window, overscan included, must fit before any drift offset", ErrorKind::kRange};
    }
    *lo[i] = allowed_min - a.box_min;
    *hi[i] = allowed_max - a.box_max;
  }
  return l;
}

DriftStatus DriftLimiter::apply(const DriftComponents& c) const {
  DriftStatus s;
  s.components = c;
  s.requested = sum(sum(sum(c.user, c.thermal), c.image), c.sensor);
  s.applied.x = saturate(s.requested.x, lo_.x, hi_.x, &s.saturated_x);
  s.applied.y = saturate(s.requested.y, lo_.y, hi_.y, &s.saturated_y);
  return s;
}

}  // namespace spmscan
