// propeller_shift.cpp: Δα2 of (2020:72) for the smooth loop with a zero split.
#include "family/propeller_shift.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "family/shifted_solve.hpp"
#include "family/shifted_solved_loop.hpp"
#include "family/smooth.hpp"
#include "model/param_check.hpp"

namespace spmscan {

namespace {

constexpr double kAlphaD = std::numbers::pi / 6.0;  // y = by·sin α = by/2
constexpr double kMaxShift = 1.3;                   // |Δα2| searched, rad (below π/2)

}  // namespace

Result<std::shared_ptr<const FamilyCurve>> make_propeller_shift(const FamilySpec& spec) {
  const double ad = spec.get("a_d");
  LoopParams p;
  p.a = 0.0, p.bx = spec.get("bx"), p.by = spec.get("by"), p.m = spec.get_int("m"),
  p.n = spec.get_int("n");
  // (2020:72): x(α_d) − x(π − α_d) = 2a_d, x with the corrected â, b̂x of (2020:23).
  const auto f = [&](double shift) {
    LoopParams q = p;
    q.dalpha2_rad = shift;
    const auto loop = Loop::make(q);
    if (!loop) return std::numeric_limits<double>::quiet_NaN();
    return loop->at(kAlphaD).x - loop->at(std::numbers::pi - kAlphaD).x - 2.0 * ad;
  };
  // The smallest |Δα2| that gives a_d, trying positive shifts first.
  const double tol = 1e-12 * (p.bx + ad);
  auto shift = solve_scalar(f, 0.0, kMaxShift, 1000, tol);
  if (!shift) {
    if (auto neg = solve_scalar([&](double t) { return f(-t); }, 0.0, kMaxShift, 1000, tol))
      shift = -*neg;
  }
  if (!shift) {
    return check::bad("a_d", ad, "a split at half height a phase shift Δα2 can give",
                      "(2020:72) has no root with |Δα2| ≤ 1.3 rad");
  }
  p.dalpha2_rad = *shift;
  auto inner = make_family(smooth_spec(p));
  if (!inner) return inner.error();
  std::vector<DerivedValue> derived{
      {"dalpha2_rad", *shift, "phase shift Δα2 solved from (2020:72)"},
      {"alpha_d_rad", kAlphaD, "α_d = π/6: y(α_d) = by/2"}};
  return SolvedLoop::of(*family_by_name("propeller_shift"), spec, inner.value(), std::move(derived),
                        2);
}

}  // namespace spmscan
