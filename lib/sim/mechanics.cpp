// mechanics.cpp: the exact zero-order-hold discretization by a 3×3 matrix exponential.
#include "sim/mechanics.hpp"

#include <cmath>
#include <numbers>

#include "model/param_check.hpp"

namespace spmscan {

using check::bad;
using check::within;

namespace {

using M3 = double[3][3];

void mul(const M3& a, const M3& b, M3& out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out[i][j] = 0.0;
      for (int k = 0; k < 3; ++k)
        out[i][j] += a[i][k] * b[k][j];
    }
  }
}

// e^A by scaling and squaring with a Taylor series: A/2^s has norm ≤ 1/2, where 20 terms are
// exact to rounding. [[A, B], [0, 0]] exponentiates to [[Φ, Γ], [0, 1]]: the ZOH in one go.
void expm(const M3& a, M3& out) {
  double norm = 0.0;
  for (const auto& row : a) {
    double s = 0.0;
    for (double v : row)
      s += std::abs(v);
    norm = std::max(norm, s);
  }
  int squarings = 0;
  while (norm > 0.5 && squarings < 200) {
    norm *= 0.5;
    ++squarings;
  }
  const double scale = std::ldexp(1.0, -squarings);
  M3 x, term, tmp;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      x[i][j] = a[i][j] * scale;
      term[i][j] = i == j ? 1.0 : 0.0;
      out[i][j] = term[i][j];
    }
  }
  for (int k = 1; k <= 20; ++k) {
    mul(term, x, tmp);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        term[i][j] = tmp[i][j] / k;
        out[i][j] += term[i][j];
      }
    }
  }
  for (int s = 0; s < squarings; ++s) {
    mul(out, out, tmp);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j)
        out[i][j] = tmp[i][j];
    }
  }
}

}  // namespace

Result<MechanicsConfig> validate(const MechanicsConfig& c, const std::string& prefix) {
  if (c.order < 0 || c.order > 2) return bad(prefix + "order", c.order, "0 (off), 1 or 2");
  if (!within(c.frequency_Hz, 1e-3, 1e8)) {
    return bad(prefix + "frequency_Hz", c.frequency_Hz, "1e-3 … 1e8 Hz");
  }
  if (!within(c.damping, 1e-3, 10.0)) return bad(prefix + "damping", c.damping, "1e-3 … 10");
  return c;
}

Result<Mechanics> Mechanics::make(const MechanicsConfig& c, double sample_rate_Hz) {
  auto ok = validate(c);
  if (!ok) return ok.error();
  Mechanics m;
  if (c.order == 0) return m;
  const double w = 2.0 * std::numbers::pi * c.frequency_Hz, dt = 1.0 / sample_rate_Hz;
  // In the state (x, ẋ/ω) every entry of A·dt is ω·dt times an O(1) number: a balanced matrix,
  // so the scaling and squaring loses no accuracy even for ω·dt ≫ 1.
  const double wdt = w * dt;
  M3 a{};
  if (c.order == 1) {  // the velocity state stays 0: ẋ = ω(u − x)
    a[0][0] = -wdt;
    a[0][2] = wdt;
  } else {
    a[0][1] = wdt;
    a[1][0] = -wdt;
    a[1][1] = -2.0 * c.damping * wdt;
    a[1][2] = wdt;
  }
  M3 e;
  expm(a, e);
  m.phi_[0] = e[0][0];
  m.phi_[1] = e[0][1] / w;
  m.phi_[2] = e[1][0] * w;
  m.phi_[3] = e[1][1];
  m.gam_[0] = e[0][2];
  m.gam_[1] = e[1][2] * w;
  return m;
}

}  // namespace spmscan
