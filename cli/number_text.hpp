// number_text.hpp: numbers as the CLI prints them for people — significant digits, a true minus.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace spmscan::cli {

/// s with a leading '-' written as a true minus sign ("−0.5"), for text people read.
inline std::string with_true_minus(std::string s) {
  return !s.empty() && s[0] == '-' ? "−" + s.substr(1) : s;
}

/// v in `digits` significant digits with a true minus ("−0.1235"); for parsers: check::num.
inline std::string display_num(double v, int digits = 4) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return with_true_minus(buf);
}

/// display_num in four digits, but without an exponent for 1e4 ≤ |v| < 1e9 (the volts and
/// nanometres of a real scanner: "12345", not "1.234e+04").
inline std::string axis_num(double v) {
  if (!(std::abs(v) >= 1e4 && std::abs(v) < 1e9)) return display_num(v, 4);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", v);
  return with_true_minus(buf);
}

}  // namespace spmscan::cli
