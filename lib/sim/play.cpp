// play.cpp: validation of a play bank and the play operator's per-sample update.
#include "sim/play.hpp"

#include <algorithm>
#include <cmath>

#include "model/param_check.hpp"

namespace spmscan {

using check::bad;
using check::num;
using check::within;

namespace {

std::string at(const std::string& field, std::size_t i) {
  return field + "[" + std::to_string(i) + "]";
}

constexpr double kMaxWeight = 1e6;  // nm per V: a thousand times any real scanner

}  // namespace

Result<PlayConfig> validate(const PlayConfig& c, double v_sat_V, const std::string& prefix) {
  const std::string thr = prefix + "thresholds_V", wts = prefix + "weights_nm_per_V";
  const std::size_t n = c.thresholds_V.size();
  if (n > kMaxPlayOperators) {
    return bad(thr, static_cast<double>(n), "at most " + std::to_string(kMaxPlayOperators),
               "the count of operators");
  }
  if (c.weights_nm_per_V.size() != n) {
    return bad(wts, static_cast<double>(c.weights_nm_per_V.size()),
               "as many weights as " + thr + " (" + std::to_string(n) + ")", "the count given");
  }
  double partial = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = c.thresholds_V[i], w = c.weights_nm_per_V[i];
    const double lo = i == 0 ? 0.0 : c.thresholds_V[i - 1];
    if (!within(r, lo, v_sat_V)) {
      return bad(at(thr, i), r, num(lo) + " … " + num(v_sat_V) + " V",
                 "ascending, within the drive range");
    }
    if (!within(w, -kMaxWeight, kMaxWeight)) {
      return bad(at(wts, i), w, "-1e6 … 1e6 nm/V");
    }
    partial += w;
    if (partial < 0.0) {
      return bad(at(wts, i), w, "≥ " + num(w - partial),
                 "the weights up to each threshold must sum to ≥ 0, or a branch descends");
    }
  }
  return c;
}

Result<PlayBank> PlayBank::make(const PlayConfig& c, double v_sat_V) {
  if (auto r = validate(c, v_sat_V); !r) return r.error();
  PlayBank b;
  b.cfg_ = c;
  b.vsat_ = v_sat_V;
  b.z_.assign(c.thresholds_V.size(), 0.0);
  b.reset(-1);
  return b;
}

void PlayBank::reset(int at) {
  v_ = at == 0 ? 0.0 : (at > 0 ? vsat_ : -vsat_);
  for (std::size_t i = 0; i < z_.size(); ++i) {
    // Arriving at ±v_sat leaves every play at the far edge of its dead band.
    const double r = cfg_.thresholds_V[i];
    z_[i] = at == 0 ? 0.0 : (at > 0 ? vsat_ - r : -vsat_ + r);
  }
  sum();
}

void PlayBank::sum() {
  double y = 0.0;
  for (std::size_t i = 0; i < z_.size(); ++i)
    y += cfg_.weights_nm_per_V[i] * z_[i];
  y_ = y;
}

double PlayBank::step(double v) noexcept {
  if (!std::isfinite(v)) return y_;
  v_ = v;
  const double* r = cfg_.thresholds_V.data();
  for (std::size_t i = 0; i < z_.size(); ++i)
    z_[i] = std::clamp(z_[i], v - r[i], v + r[i]);  // max(v − r, min(v + r, z))
  sum();
  return y_;
}

}  // namespace spmscan
