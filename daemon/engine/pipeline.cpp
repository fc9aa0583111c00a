// pipeline.cpp: the window, linear, cross-fade, plane and limits stages, and the slew rule.
#include "engine/pipeline.hpp"

#include <algorithm>
#include <cmath>

namespace spmscan::engine {

void map_targets(const Window& w0, const Window& w1, AxisNm off0, AxisNm off1, bool moving,
                 std::span<const double> u, std::span<const double> v, std::span<double> x,
                 std::span<double> y) {
  w1.map(u, v, off1, x, y);
  if (!moving) return;
  const std::size_t n = std::min({u.size(), v.size(), x.size(), y.size()});
  const double inv = 1.0 / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const AxisNm a = w0.at(u[i], v[i]);
    const double f = static_cast<double>(i + 1) * inv;
    x[i] = f * x[i] + (1.0 - f) * (a.x + off0.x);
    y[i] = f * y[i] + (1.0 - f) * (a.y + off0.y);
  }
}

void linear_drive(const LinearGain& g, std::span<const double> y, std::span<double> x) {
  const std::size_t n = std::min(y.size(), x.size());
  for (std::size_t i = 0; i < n; ++i)
    x[i] = g.x0 + (y[i] - g.y0) * g.v_per_nm;
}

double crossfade(std::span<const double> comp, std::span<const double> lin, double w, double target,
                 double step, std::span<double> out) {
  const std::size_t n = std::min({comp.size(), lin.size(), out.size()});
  for (std::size_t i = 0; i < n; ++i) {
    slew_towards(&w, target, step);
    out[i] = w * comp[i] + (1.0 - w) * lin[i];
  }
  return w;
}

void compensated_drive(const LinearGain& g, std::span<const double> y, std::span<const double> comp,
                       std::span<double> out) {
  const std::size_t n = std::min({y.size(), comp.size(), out.size()});
  for (std::size_t i = 0; i < n; ++i) {
    const double c = comp[i];
    // 1·c + 0·lin: only a zero c can take the sign of 0·lin (lin = x0 + (y − y0)·bx/by).
    out[i] = c != 0.0 ? c : c + 0.0 * (g.x0 + (y[i] - g.y0) * g.v_per_nm);
  }
}

void plane_drive(const Window& w, double gain, std::span<const double> u, std::span<const double> v,
                 std::span<double> z) {
  w.plane(u, v, z);
  const std::size_t n = std::min({u.size(), v.size(), z.size()});
  for (std::size_t i = 0; i < n; ++i)
    z[i] *= gain;
}

bool slew_towards(double* cur, double target, double max_step) {
  const double d = target - *cur;
  if (d > max_step) {
    *cur += max_step;
    return true;
  }
  if (d < -max_step) {
    *cur -= max_step;
    return true;
  }
  *cur = target;
  return false;
}

bool slew_point(AxisNm* cur, AxisNm target, double max_step) {
  const double dx = target.x - cur->x, dy = target.y - cur->y;
  const double d = std::hypot(dx, dy);
  if (d <= max_step) {
    *cur = target;
    return false;
  }
  cur->x += dx * (max_step / d);
  cur->y += dy * (max_step / d);
  return true;
}

LimitStats limit_channel(std::span<double> v, double lo, double hi, double max_step, double* prev) {
  LimitStats st;
  double p = *prev;
  for (double& x : v) {
    if (x < lo || x > hi || std::isnan(x)) {
      ++st.clamped;
      x = std::isnan(x) ? p : std::clamp(x, lo, hi);
    }
    double out = p;
    st.slew_limited += slew_towards(&out, x, max_step);
    x = out;
    p = out;
  }
  *prev = p;
  return st;
}

}  // namespace spmscan::engine
