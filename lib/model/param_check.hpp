// param_check.hpp: configure-time helpers that build a ParamError naming field, value and range.
#pragma once

#include <charconv>
#include <string>
#include <utility>

#include "model/result.hpp"

namespace spmscan::check {

/// The shortest text that reads back as v (0.1 prints as "0.1").
inline std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// The error of `field` holding v, outside `allowed` (with an optional reason).
inline ParamError bad(std::string field, double v, std::string allowed, std::string reason = {}) {
  return {std::move(field), num(v), std::move(allowed), std::move(reason)};
}

/// lo ≤ v ≤ hi; false for NaN.
inline bool within(double v, double lo, double hi) {
  return v >= lo && v <= hi;
}

}  // namespace spmscan::check
