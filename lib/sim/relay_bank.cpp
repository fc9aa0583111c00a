// relay_bank.cpp: validation of a relay bank and the relays' per-sample switching.
#include "sim/relay_bank.hpp"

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

}  // namespace

Result<RelayConfig> validate(const RelayConfig& c, double v_sat_V, const std::string& prefix) {
  const std::string up = prefix + "up_V", down = prefix + "down_V", wts = prefix + "weights_nm";
  const std::size_t n = c.up_V.size();
  if (n > kMaxRelays) {
    return bad(up, static_cast<double>(n), "at most " + std::to_string(kMaxRelays),
               "the count of relays");
  }
  const std::string same = " (" + std::to_string(n) + ")";
  if (c.down_V.size() != n) {
    return bad(down, static_cast<double>(c.down_V.size()), "as many as " + up + same,
               "the count given");
  }
  if (c.weights_nm.size() != n) {
    return bad(wts, static_cast<double>(c.weights_nm.size()), "as many as " + up + same,
               "the count given");
  }
  const std::string range = num(-v_sat_V) + " … " + num(v_sat_V) + " V";
  for (std::size_t i = 0; i < n; ++i) {
    const double a = c.up_V[i], b = c.down_V[i], w = c.weights_nm[i];
    // Beyond the drive range a relay could not be saturated, and reset() would be a guess.
    if (!within(a, -v_sat_V, v_sat_V)) return bad(at(up, i), a, range, "the drive range");
    if (!within(b, -v_sat_V, a)) {
      return bad(at(down, i), b, num(-v_sat_V) + " … " + at(up, i) + " = " + num(a) + " V",
                 "a relay switches down at or below where it switches up");
    }
    if (!within(w, 0.0, 1e9)) return bad(at(wts, i), w, "0 … 1e9 nm");
  }
  return c;
}

Result<RelayBank> RelayBank::make(const RelayConfig& c, double v_sat_V) {
  if (auto r = validate(c, v_sat_V); !r) return r.error();
  RelayBank b;
  b.cfg_ = c;
  b.vsat_ = v_sat_V;
  b.s_.assign(c.up_V.size(), -1);
  b.reset(-1);
  return b;
}

void RelayBank::reset(int at) {
  v_ = at == 0 ? 0.0 : (at > 0 ? vsat_ : -vsat_);
  for (std::size_t i = 0; i < s_.size(); ++i) {
    const double a = cfg_.up_V[i], b = cfg_.down_V[i];
    if (at != 0) {
      s_[i] = at > 0 ? 1 : -1;
    } else {
      // Each amplitude of the alternation ends going down: a relay whose β is nearer to 0 V
      // than its α is left down; then the input 0 V itself switches the relays it reaches.
      s_[i] = a + b < 0.0 ? 1 : -1;
      if (0.0 >= a) {
        s_[i] = 1;
      } else if (0.0 <= b) {
        s_[i] = -1;
      }
    }
  }
  sum();
}

void RelayBank::sum() {
  double y = 0.0;
  for (std::size_t i = 0; i < s_.size(); ++i)
    y += cfg_.weights_nm[i] * s_[i];
  y_ = y;
}

double RelayBank::step(double v) noexcept {
  if (!std::isfinite(v)) return y_;
  v_ = v;
  const double* a = cfg_.up_V.data();
  const double* b = cfg_.down_V.data();
  for (std::size_t i = 0; i < s_.size(); ++i) {
    if (v >= a[i]) {
      s_[i] = 1;
    } else if (v <= b[i]) {
      s_[i] = -1;
    }
  }
  sum();
  return y_;
}

}  // namespace spmscan
