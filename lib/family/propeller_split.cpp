// propeller_split.cpp: the loop split along both axes, and the Propeller of (2020:67–68).
#include "family/propeller_split.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "family/shifted_solve.hpp"
#include "model/param_check.hpp"

namespace spmscan {

namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

std::shared_ptr<const FamilyCurve> SplitLoop::of(const FamilyInfo& info, FamilySpec spec,
                                                 SplitCoefficients c,
                                                 std::vector<DerivedValue> derived, int sub_loops) {
  return std::shared_ptr<const FamilyCurve>(
      new SplitLoop(info, std::move(spec), c, std::move(derived), sub_loops));
}

double SplitLoop::branch_start(Branch b) const {
  const double phi = std::atan2(c_.ay, c_.by);  // y = R·sin(α + φ)
  return (b == Branch::kAscending ? -kPi / 2.0 : kPi / 2.0) - phi;
}

SaturationPoints SplitLoop::saturation() const {
  const double up = branch_start(Branch::kDescending);
  const double down = branch_start(Branch::kAscending) + 2.0 * kPi;
  const CurvePoint<double> u = at(up), d = at(down);
  return {{up, u.x, u.y}, {down, d.x, d.y}};
}

std::pair<double, double> propeller_alpha_d(double ay, double by) {
  // (2020:67): cos α_d1,2 = by·(a_y ± √(4a_y² + 3by²)) / (2(a_y² + by²)).
  const double r = std::sqrt(4.0 * ay * ay + 3.0 * by * by), q = 2.0 * (ay * ay + by * by);
  return {std::acos(by * (ay + r) / q), std::acos(by * (ay - r) / q)};
}

Result<std::shared_ptr<const FamilyCurve>> make_propeller_split(const FamilySpec& spec) {
  const double a = spec.get("a"), ad = spec.get("a_d"), bx = spec.get("bx"), by = spec.get("by");
  const int n = spec.get_int("n");
  const auto x = [&](double alpha) {
    return a * std::cos(alpha) + bx * std::pow(std::sin(alpha), n);
  };
  // (2020:68); NaN where a root of (2020:67) is spurious (its y is not by/2: squaring added it).
  const auto f = [&](double ay) {
    const auto [d1, d2] = propeller_alpha_d(ay, by);
    for (double d : {d1, d2})
      if (std::abs(ay * std::cos(d) + by * std::sin(d) - by / 2.0) > 1e-9 * by)
        return std::numeric_limits<double>::quiet_NaN();
    return x(d1) - x(d2) - 2.0 * ad;
  };
  const auto ay = solve_scalar(f, -10.0 * by, 10.0 * by, 2000, 1e-12 * (bx + ad));
  if (!ay) {
    return ParamError{"a_d", check::num(ad), "a split the vertical split a_y can give",
                      "(2020:68) has no root for |a_y| ≤ 10·by"};
  }
  const auto [d1, d2] = propeller_alpha_d(*ay, by);
  std::vector<DerivedValue> derived{
      {"a_y", *ay, "vertical split a_y solved from (2020:68)"},
      {"alpha_d1_rad", d1, "α_d1 of (2020:67): ascending branch at y = by/2"},
      {"alpha_d2_rad", d2, "α_d2 of (2020:67): descending branch at y = by/2"}};
  return SplitLoop::of(*family_by_name("propeller_split"), spec, {a, bx, *ay, by, n},
                       std::move(derived), 2);
}

}  // namespace spmscan
