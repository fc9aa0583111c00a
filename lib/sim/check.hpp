// check.hpp: shared helpers of lib/sim for naming a rejected field, its value and its range.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "model/result.hpp"

namespace spmscan::sim_detail {

/// A double printed exactly enough to be read back ("%.17g").
inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The error of `field` (its full path) holding v, which lies outside `allowed`.
inline ParamError bad(const std::string& field, double v, const std::string& allowed,
                      std::string reason = {}) {
  return {field, num(v), allowed, std::move(reason)};
}

/// True when lo ≤ v ≤ hi (false for NaN).
inline bool in(double v, double lo, double hi) {
  return v >= lo && v <= hi;
}

}  // namespace spmscan::sim_detail
