// data_check.cpp: lengths, counts, finiteness and non-constant columns of measured points.
#include "fit/data_check.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "model/param_check.hpp"

namespace spmscan {

std::string fit_points_text(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " point" : " points");
}

Result<bool> check_fit_data(std::span<const double> x, std::span<const double> y) {
  using check::num;
  const std::size_t n = x.size();
  if (y.size() != n) {
    return ParamError{
        "y", fit_points_text(y.size()), "as many points as x (" + fit_points_text(n) + ")", {}};
  }
  if (n < kMinFitPoints) {
    return ParamError{"x", fit_points_text(n), "at least " + fit_points_text(kMinFitPoints), {}};
  }
  for (const auto& [name, v] : {std::pair{"x", x}, std::pair{"y", y}}) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(v[i])) {
        return ParamError{name, num(v[i]), "finite numbers",
                          std::string(name) + "[" + std::to_string(i) + "] is not finite"};
      }
    }
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    if (*lo == *hi) {
      return ParamError{name, num(*lo) + " at every point", "at least two different values",
                        "a constant column holds no loop"};
    }
  }
  return true;
}

}  // namespace spmscan
