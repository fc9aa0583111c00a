// approximation.cpp: Δ, δ, ⟨δ⟩, σ of a model loop against measured points (1995:40–43, 2020:90).
#include "model/approximation.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "model/characteristic.hpp"
#include "model/param_check.hpp"

namespace spmscan {
namespace {

using check::num;

std::string points(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " point" : " points");
}

// The first non-finite value of v, reported by index.
const double* first_non_finite(std::span<const double> v) {
  for (const double& e : v) {
    if (!std::isfinite(e)) return &e;
  }
  return nullptr;
}

}  // namespace

Result<ApproximationErrors> approximation_errors(const Curve& c, std::span<const double> x,
                                                 std::span<const double> y) {
  const std::size_t n = x.size();
  if (n < 3) return ParamError{"x", points(n), "at least 3 points", {}};
  if (y.size() != n) {
    return ParamError{"y", points(y.size()), "as many points as x (" + points(n) + ")", {}};
  }
  for (const auto& [name, v] : {std::pair{"x", x}, std::pair{"y", y}}) {
    if (const double* bad = first_non_finite(v)) {
      return ParamError{
          name, num(*bad), "finite numbers",
          std::string(name) + "[" + std::to_string(bad - v.data()) + "] is not finite"};
    }
  }
  bool constant = true;
  for (std::size_t i = 1; i < n && constant; ++i)
    constant = x[i] == x[0];
  if (constant) {
    return ParamError{"x", num(x[0]) + " at every point", "at least two different values",
                      "the branch of each point follows from the direction of x"};
  }
  const double by = c.y_scale();
  if (!(by > 0.0) || !std::isfinite(by)) {
    return ParamError{"by", num(by), "by > 0 (the curve's output scale)", {}};
  }

  ApproximationErrors e{};
  double sum_abs = 0.0, sum_sq = 0.0;
  std::size_t next = 0;  // first index after i whose x differs from x[i], or n
  std::size_t prev = n;  // last index before i whose x differs from x[i], or n for none
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && x[i] != x[i - 1]) prev = i - 1;
    if (i == 0 || x[i] != x[i - 1]) {  // on a plateau of equal x, next stays where it is
      next = i + 1;
      while (next < n && x[next] == x[i])
        ++next;
    }
    // Direction of x: toward the next different point, which away from turning points is the
    // sign of the central difference and at a turning point is the side the data leaves to;
    // the last run of points has no next one and keeps the direction it arrived with.
    const bool ascending = next < n ? x[next] > x[i] : x[i] > x[prev];
    const BranchValue v = branch_y(c, ascending ? Branch::kAscending : Branch::kDescending, x[i]);
    const double d = std::abs(v.y - y[i]);
    e.max_abs = std::max(e.max_abs, d);
    sum_abs += d;
    sum_sq += d * d;
    if (ascending) ++e.ascending_points;
    if (v.status != BranchStatus::kOk) ++e.beyond_range_points;
  }
  const double count = static_cast<double>(n);
  e.points = static_cast<int>(n);
  e.max_rel_percent = e.max_abs / by * 100.0;                 // (1995:41)
  e.mean_rel_percent = sum_abs / count / (2.0 * by) * 100.0;  // (2020:90)
  e.rms = std::sqrt(sum_sq / count);                          // (1995:43)
  return e;
}

}  // namespace spmscan
