// propeller_squeeze.cpp: the powered loop and the split a of (2020:70–71).
#include "family/propeller_squeeze.hpp"

#include <cmath>
#include <numbers>

#include "family/shifted_solve.hpp"
#include "model/param_check.hpp"

namespace spmscan {

PowerLoop::PowerLoop(const FamilyInfo& info, FamilySpec spec, Loop loop, int k, int l,
                     std::vector<DerivedValue> derived)
    : FamilyCurve(info, std::move(spec)),
      loop_(std::move(loop)),
      k_(k),
      l_(l),
      A_(std::pow(loop_.params().bx, 1 - k)),
      B_(std::pow(loop_.params().by, 1 - l)),
      derived_(std::move(derived)) {}

std::shared_ptr<const FamilyCurve> PowerLoop::of(const FamilyInfo& info, FamilySpec spec, Loop loop,
                                                 int k, int l, std::vector<DerivedValue> derived) {
  return std::shared_ptr<const FamilyCurve>(
      new PowerLoop(info, std::move(spec), std::move(loop), k, l, std::move(derived)));
}

SaturationPoints PowerLoop::saturation() const {
  const double up = loop_.branch_start(Branch::kDescending);
  const double down = loop_.branch_start(Branch::kAscending) + 2.0 * std::numbers::pi;
  const CurvePoint<double> u = at(up), d = at(down);
  return {{up, u.x, u.y}, {down, d.x, d.y}};
}

double squeeze_alpha_d(int l) {
  return std::asin(std::pow(2.0, -1.0 / l));
}

double squeeze_split_k3(double ad, double A, double bx, int m, int n, double alpha_d) {
  // (2020:71): Cardano's root of A·u³ + 3A·v²·u = a_d, u = a·cos^m α_d, v = bx·sinⁿ α_d.
  const double v2 = bx * bx * std::pow(std::sin(alpha_d), 2 * n);
  const double r = ad + std::sqrt(4.0 * A * A * v2 * v2 * v2 + ad * ad);
  return (std::cbrt(2.0 * A * r * r) - 2.0 * A * v2) /
         (std::pow(std::cos(alpha_d), m) * std::cbrt(4.0 * A * A * r));
}

Result<std::shared_ptr<const FamilyCurve>> make_propeller_squeeze(const FamilySpec& spec) {
  const double ad = spec.get("a_d"), bx = spec.get("bx"), by = spec.get("by");
  const int m = spec.get_int("m"), n = spec.get_int("n"), k = spec.get_int("k"),
            l = spec.get_int("l");
  const double A = std::pow(bx, 1 - k), ald = squeeze_alpha_d(l);
  const double c = std::pow(std::cos(ald), m), s = bx * std::pow(std::sin(ald), n);
  // (2020:70): x̄(α_d) − x̄(π − α_d) = 2a_d with x = a·cos^m α + bx·sinⁿ α (cos^m flips sign).
  const auto f = [&](double a) {
    return A * (std::pow(a * c + s, k) - std::pow(s - a * c, k)) - 2.0 * ad;
  };
  const auto a = solve_scalar(f, 0.0, 10.0 * bx, 2000, 1e-12 * (bx + ad));
  if (!a) {
    return check::bad("a_d", ad, "a split at half height the loop can reach",
                      "(2020:70) has no root a in [0, 10·bx]");
  }
  LoopParams p;
  p.a = *a, p.bx = bx, p.by = spec.get("by"), p.m = m, p.n = n;
  auto loop = Loop::make(p);
  if (!loop) return loop.error();
  std::vector<DerivedValue> derived{{"a", *a, "split a solved from (2020:70)"},
                                    {"alpha_d_rad", ald, "α_d: ȳ(α_d) = by/2 (2020:69)"},
                                    {"A", A, "x scale A = bx^(1−k) (2020:27)"},
                                    {"B", std::pow(by, 1 - l), "y scale B = by^(1−l) (2020:27)"}};
  if (k == 3)
    derived.push_back({"a_closed", squeeze_split_k3(ad, A, bx, m, n, ald),
                       "split a by the closed form (2020:71), k = 3"});
  return PowerLoop::of(*family_by_name("propeller_squeeze"), spec, loop.value(), k, l,
                       std::move(derived));
}

}  // namespace spmscan
