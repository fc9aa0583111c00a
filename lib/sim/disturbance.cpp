// disturbance.cpp: validation and set-up of drift and sensor noise.
#include "sim/disturbance.hpp"

#include "model/param_check.hpp"

namespace spmscan {

using check::bad;
using check::within;

Result<DriftConfig> validate(const DriftConfig& c, const std::string& prefix) {
  if (!within(c.rate_nm_per_s, -1e3, 1e3)) {
    return bad(prefix + "rate_nm_per_s", c.rate_nm_per_s, "−1e3 … 1e3 nm/s");
  }
  if (!within(c.thermal_nm, -1e6, 1e6)) {
    return bad(prefix + "thermal_nm", c.thermal_nm, "−1e6 … 1e6 nm");
  }
  if (!within(c.thermal_tau_s, 1e-3, 1e7)) {
    return bad(prefix + "thermal_tau_s", c.thermal_tau_s, "1e-3 … 1e7 s");
  }
  return c;
}

Result<NoiseConfig> validate(const NoiseConfig& c, const std::string& prefix) {
  if (!within(c.sigma_nm, 0.0, 1e6)) return bad(prefix + "sigma_nm", c.sigma_nm, "0 … 1e6 nm");
  if (!(c.bandwidth_Hz == 0.0 || within(c.bandwidth_Hz, 0.1, 1e8))) {
    return bad(prefix + "bandwidth_Hz", c.bandwidth_Hz, "0 (unlimited) or 0.1 … 1e8 Hz");
  }
  if (!within(c.offset_nm, -1e6, 1e6))
    return bad(prefix + "offset_nm", c.offset_nm, "−1e6 … 1e6 nm");
  return c;
}

Drift::Drift(const DriftConfig& c, double sample_rate_Hz) {
  if (!c.enabled) return;
  const double dt = 1.0 / sample_rate_Hz;
  per_sample_ = c.rate_nm_per_s * dt;
  target_ = c.thermal_nm;
  alpha_ = -std::expm1(-dt / c.thermal_tau_s);
}

}  // namespace spmscan
