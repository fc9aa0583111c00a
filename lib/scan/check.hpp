// check.hpp: configure-time validation helpers shared by lib/scan (internal, not a public API).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "model/result.hpp"

namespace spmscan::scan_check {

/// A double printed with full precision, as in the model's errors.
inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The ParamError of a rejected number.
inline ParamError bad(std::string field, double v, std::string allowed, std::string reason = {}) {
  return {std::move(field), num(v), std::move(allowed), std::move(reason)};
}

/// lo ≤ v ≤ hi; false for NaN.
inline bool within(double v, double lo, double hi) {
  return v >= lo && v <= hi;
}

}  // namespace spmscan::scan_check
