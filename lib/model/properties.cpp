// properties.cpp: coercivity, remanence, derivatives, area and harmonic linearization of a loop.
#include "model/properties.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include "model/binomial.hpp"
#include "model/brent.hpp"

namespace spmscan {
namespace {

// Brent tolerance: α is in radians of O(1), so 1e-15 is at the rounding level.
constexpr double kRootTol = 1e-15;

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Samples per period for locating axis crossings: powers up to kMaxPower make features about
// 1/√99 ≈ 0.1 rad wide, still ~30 samples.
constexpr int kInterceptSamples = 2048;
// A local extremum of the sampled function within this fraction of its largest |value| counts as
// a touching zero (Bat loops: y = by·sin²α touches y = 0 without crossing it).
constexpr double kTouchTolerance = 1e-9;
// A first-harmonic phasor below this fraction of the largest |sample| is taken as absent.
constexpr double kNoHarmonic = 1e-12;

// Adds one crossing, keeping value[] sorted; crossings beyond kMaxIntercepts are dropped.
void add_intercept(Intercepts& r, double value, double alpha) {
  if (r.count >= kMaxIntercepts) return;
  if (alpha < 0.0) alpha += kTwoPi;  // the first dip bracket starts one step before α = 0
  if (alpha >= kTwoPi) alpha -= kTwoPi;
  int i = r.count++;
  for (; i > 0 && r.value[i - 1] > value; --i) {
    r.value[i] = r.value[i - 1];
    r.alpha[i] = r.alpha[i - 1];
  }
  r.value[i] = value;
  r.alpha[i] = alpha;
}

// Zeros over one period of the coordinate `zero_y ? y : x`; the other coordinate is reported.
Intercepts intercepts(const Curve& c, bool zero_y) {
  auto f = [&](double al) {
    const CurvePoint<double> p = c.at(al);
    return zero_y ? p.y : p.x;
  };
  auto df = [&](double al) {
    const CurvePoint<Jet> p = c.jet_at(al);
    return zero_y ? p.y.d : p.x.d;
  };
  auto other = [&](double al) {
    const CurvePoint<double> p = c.at(al);
    return zero_y ? p.x : p.y;
  };
  constexpr int N = kInterceptSamples;
  constexpr double h = kTwoPi / N;
  std::array<double, N> v;  // on the stack: no heap allocation
  double scale = 0.0;
  for (int j = 0; j < N; ++j) {
    v[j] = f(h * j);
    scale = std::max(scale, std::abs(v[j]));
  }
  const double touch = kTouchTolerance * scale;
  auto at = [&](int j) { return v[(j % N + N) % N]; };

  Intercepts r;
  for (int i = 0; i < N; ++i) {
    const double a0 = h * i, a1 = h * (i + 1);
    const double f0 = v[i], f1 = at(i + 1), fm = at(i - 1);
    if (f0 == 0.0) {
      add_intercept(r, other(a0), a0);
    } else if ((f0 < 0.0) != (f1 < 0.0) && f1 != 0.0) {  // a crossing inside (a0, a1)
      const double ar = brent_root(f, a0, a1, f0, f1, kRootTol);
      add_intercept(r, other(ar), ar);
    } else if (f1 != 0.0 && fm != 0.0 && (fm < 0.0) == (f0 < 0.0) && std::abs(f0) < std::abs(fm) &&
               std::abs(f0) <= std::abs(f1)) {
      // The samples approach the axis and recede on the same side: either a touching zero or
      // two crossings closer than one sample step. Find the extremum where f′ changes sign.
      const double lo = a0 - h, hi = a1;
      const double dlo = df(lo), dhi = df(hi);
      if ((dlo < 0.0) == (dhi < 0.0) && dlo != 0.0 && dhi != 0.0) continue;
      const double ae = brent_root(df, lo, hi, dlo, dhi, kRootTol);
      const double fe = f(ae);
      if (std::abs(fe) <= touch) {
        add_intercept(r, other(ae), ae);
      } else if ((fe < 0.0) != (f0 < 0.0)) {
        const double r0 = brent_root(f, lo, ae, fm, fe, kRootTol),
                     r1 = brent_root(f, ae, hi, fe, f1, kRootTol);
        add_intercept(r, other(r0), r0);
        add_intercept(r, other(r1), r1);
      }
    }
  }
  return r;
}

double half_spread(const Intercepts& r) {
  if (r.count == 0) return kNaN;  // the curve never reaches the axis
  return 0.5 * (r.value[r.count - 1] - r.value[0]);
}

bool has_phase_shifts(const LoopParams& p) {
  return p.dalpha1_rad != 0.0 || p.dalpha2_rad != 0.0 || p.dalpha3_rad != 0.0;
}
bool has_tilt(const LoopParams& p) {
  return p.rotation_theta_rad != 0.0 || p.skew_theta_rad != 0.0 || p.skew_kappa_rad != 0.0;
}
bool plain_y(const LoopParams& p) {
  return p.y_power == 1 && !p.y_abs;
}

// C_m^{(m−1)/2}/2^{m−1}: the amplitude of the first harmonic of cos^m (and of sin^m, m odd).
double first_harmonic_of_power(int m) {
  return binomial_half(m, m - 1) / std::ldexp(1.0, m - 1);
}

// The bracket of (2020:83, 85): 1 − (m+1)·Π_{k=0}^{(n−1)/2} (2k+1)/(m+n−2k), n odd. It equals
// 1 − n·∮sin^{n−1}α·cos^{m+1}α dα / ∮cos^{m+1}α dα, the share of the tilt kernel in the area.
double tilt_bracket(int m, int n) {
  double prod = 1.0;
  for (int k = 0; k <= (n - 1) / 2; ++k)
    prod *= (2.0 * k + 1.0) / (m + n - 2.0 * k);
  return 1.0 - (m + 1) * prod;
}

}  // namespace

Intercepts x_intercepts(const Curve& c) {
  return intercepts(c, true);
}
Intercepts y_intercepts(const Curve& c) {
  return intercepts(c, false);
}

double coercivity(const Curve& c) {
  return half_spread(x_intercepts(c));
}
double remanence(const Curve& c) {
  return half_spread(y_intercepts(c));
}

std::optional<double> remanence_closed(const LoopParams& p) {
  if (p.m != p.n || has_phase_shifts(p) || has_tilt(p) || !plain_y(p) || p.x0 != 0.0 ||
      p.y0 != 0.0) {
    return std::nullopt;
  }
  if (p.a == 0.0) return 0.0;  // the unsplit loop passes through the origin
  return p.by / std::sqrt(1.0 + std::pow(p.bx / p.a, 2.0 / p.m));  // (1995:11)
}

double hysteresis_percent(double remanence, double by) {
  return remanence / by * 100.0;
}

double spontaneous_polarization(const LoopParams& p) {
  return p.by * (1.0 - 1.0 / p.n);
}

double leaf_beta(const LoopParams& p) {
  return std::atan(p.by / p.bx);
}

Derivatives derivatives(const Curve& c, double alpha) {
  const CurvePoint<Jet> j = c.jet_at(alpha);
  const double xd = j.x.d, xdd = j.x.dd, yd = j.y.d, ydd = j.y.dd;
  return {yd / xd, (xd * ydd - xdd * yd) / (xd * xd * xd)};  // (1995:17), (1995:18)
}

Derivatives derivatives_1995(const LoopParams& p, double alpha) {
  const double s = std::sin(alpha), c = std::cos(alpha);
  const double a = p.a, bx = p.bx, by = p.by;
  const int m = p.m, n = p.n;
  const double den = -a * m * s * ipow(c, m - 1) + bx * n * c * ipow(s, n - 1);  // (1995:23)
  // (1995:24); its n(n−1)·sin^{n+1}α·cot³α is written n(n−1)·cos³α·sin^{n−2}α and dropped for
  // n = 1, so that the split point α = 0 of a Leaf loop gives its limit, not 0·∞.
  const double tail = n == 1 ? 0.0 : bx * by * n * (n - 1) * ipow(c, 3) * ipow(s, n - 2);
  const double num =
      a * by * m * (2 - m) * s * s * ipow(c, m - 1) + a * by * m * ipow(c, m + 1) - tail;
  return {by * c / den, num / (den * den * den)};
}

std::optional<ClosedArea> area_closed(const LoopParams& p) {
  if (!validate(p).ok() || !plain_y(p)) return std::nullopt;
  // A shift (x0, y0) adds x0·∮dy = 0: the area does not see it.
  const double s82 = kPi * p.a * p.by * first_harmonic_of_power(p.m);  // (2020:82)
  const bool shifts = has_phase_shifts(p), odd_n = p.n % 2 == 1;
  if (p.rotation_theta_rad != 0.0) {
    if (shifts || !odd_n) return std::nullopt;
    const double th = p.rotation_theta_rad;
    const double ty = std::sin(th) * (p.bx * std::cos(th) - p.by * std::sin(th));
    return ClosedArea{s82 / p.by * (ty * tilt_bracket(p.m, p.n) + p.by),  // (2020:85)
                      AreaFormula::k2020_85};
  }
  if (p.skew_kappa_rad != 0.0) {
    if (shifts || !odd_n) return std::nullopt;
    const double ty = p.bx * std::tan(p.skew_kappa_rad);
    return ClosedArea{s82 / p.by * (ty * tilt_bracket(p.m, p.n) + p.by),  // (2020:83)
                      AreaFormula::k2020_83};
  }
  // Skew along x alone (2020:29) adds tan θ·by·∮(σ − σⁿ)dσ = 0 (σ = sin(α+Δα3)): the area is
  // that of the untilted loop, for any n and any phase shifts.
  if (!shifts) return ClosedArea{s82, AreaFormula::k2020_82};
  const CorrectedParams c = corrected_params(p).value();
  const double d13 = p.dalpha1_rad - p.dalpha3_rad, d23 = p.dalpha2_rad - p.dalpha3_rad;
  // (2020:79); for even n sinⁿ has no first harmonic: C_n^{(n−1)/2} = 0 by the convention.
  const double s79 = (c.a_hat * first_harmonic_of_power(p.m) * std::cos(d13) +
                      c.bx_hat * first_harmonic_of_power(p.n) * std::sin(d23)) *
                     kPi * p.by;
  return ClosedArea{s79, AreaFormula::k2020_79};
}

double area_contour(const Curve& c, int samples) {
  // S = ∮ x·(dy/dα) dα (2020:78); the trapezoidal rule on a full period.
  const double h = kTwoPi / samples;
  double sum = 0.0;
  for (int j = 0; j < samples; ++j) {
    const CurvePoint<Jet> p = c.jet_at(h * j);
    sum += p.x.v * p.y.d;
  }
  return sum * h;
}

const char* area_formula_name(AreaFormula f) {
  switch (f) {
    case AreaFormula::k2020_79:
      return "2020:79";
    case AreaFormula::k2020_82:
      return "2020:82";
    case AreaFormula::k2020_83:
      return "2020:83";
    case AreaFormula::k2020_85:
      return "2020:85";
    case AreaFormula::kNone:
      return "none";
  }
  return "?";
}

std::optional<HarmonicLinearization> harmonic_linearization_closed(const LoopParams& p) {
  if (has_phase_shifts(p) || has_tilt(p) || !plain_y(p)) return std::nullopt;
  const int m = p.m, n = p.n;
  // C_{n+1}^{(n+1)/2} is 0 for even n (half-integer index): sin^{n+1} then has zero mean.
  const double cm = binomial_half(m + 1, m + 1), cn = binomial_half(n + 1, n + 1);
  const double a = p.a, bx = p.bx, by = p.by;
  const double den = std::ldexp(cm * cm * a * a, 2 * n) + std::ldexp(cn * cn * bx * bx, 2 * m);
  if (!(den > 0.0)) return std::nullopt;  // unsplit Crescent: x has no first harmonic
  HarmonicLinearization h;
  h.q_by = cn * bx / (std::ldexp(1.0, n) * by);                              // (1995:32)
  h.qhat_by = cm * a / (std::ldexp(1.0, m) * by);                            // (1995:32)
  h.q_bx = std::ldexp(cn * bx * by, 2 * m + n) / den;                        // (1995:37)
  h.qhat_bx = -std::ldexp(cm * a * by, 2 * n + m) / den;                     // (1995:37)
  h.amplitude = std::ldexp(by, m + n) / std::sqrt(den);                      // (1995:38)
  h.phase_rad = -std::atan2(std::ldexp(cm * a, n), std::ldexp(cn * bx, m));  // (1995:39)
  return h;
}

HarmonicLinearization harmonic_linearization(const Curve& c, int samples) {
  // First-harmonic phasors P = B + iA of A·cos α + B·sin α, by the trapezoidal rule (exact for
  // trigonometric polynomials of order < samples − 1). The phase of y cancels in the ratio, so
  // phase shifts Δα3 need no special case.
  std::complex<double> px, py;
  double xmax = 0.0, ymax = 0.0;
  const double h = kTwoPi / samples;
  for (int j = 0; j < samples; ++j) {
    const double al = h * j;
    const CurvePoint<double> p = c.at(al);
    const std::complex<double> e(std::sin(al), std::cos(al));
    px += p.x * e;
    py += p.y * e;
    xmax = std::max(xmax, std::abs(p.x));
    ymax = std::max(ymax, std::abs(p.y));
  }
  px *= 2.0 / samples;
  py *= 2.0 / samples;
  HarmonicLinearization r;
  if (std::abs(py) <= kNoHarmonic * ymax) {
    // y has no first harmonic (Bat loops): the inverse's gain is undefined, the loop's is 0.
    r = {kNaN, kNaN, 0.0, 0.0, 0.0, kNaN};
  } else if (std::abs(px) <= kNoHarmonic * xmax) {
    // x has no first harmonic (unsplit Crescent): the loop's gain is unbounded.
    r = {0.0, 0.0, kNaN, kNaN, kInf, kNaN};
  } else {
    const std::complex<double> inv = px / py;  // q(by) + j·q̂(by), (1995:31)
    const std::complex<double> w = py / px;    // W(bx) = 1/(q(by) + j·q̂(by)), (1995:35–36)
    r = {inv.real(), inv.imag(), w.real(), w.imag(), std::abs(w), std::arg(w)};
  }
  return r;
}

}  // namespace spmscan
