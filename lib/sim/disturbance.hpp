// disturbance.hpp: thermal drift of the true position and Gaussian noise of the sensor reading.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "model/result.hpp"

namespace spmscan {

/// Thermal drift added to the true position: a constant rate plus a first-order thermal state
/// that relaxes towards thermal_nm with time constant thermal_tau_s (a step of the ambient
/// temperature at reset, as after closing the microscope's hood).
struct DriftConfig {
  bool enabled = true;           ///< false: no drift
  double rate_nm_per_s = 0.05;   ///< constant drift rate; |rate| ≤ 1e3 nm/s
  double thermal_nm = 0.0;       ///< final offset of the thermal state; |offset| ≤ 1e6 nm
  double thermal_tau_s = 300.0;  ///< its time constant; 1e-3 … 1e7 s
};

/// The position sensor of SimPiezo::sensor(): reading[k] = lowpass(true)[k] + offset + noise[k]
/// (the true position is noise-free). The low-pass is first order, exact for a held input:
/// s[k] = s[k−1] + (1 − e^{−2π·f_c/f_s})·(true[k] − s[k−1]) (bandwidth_Hz = 0: none).
struct NoiseConfig {
  bool enabled = true;      ///< false: the sensor reads the true position (no noise, offset, lag)
  double sigma_nm = 0.05;   ///< standard deviation of additive Gaussian noise; 0 … 1e6 nm
  std::uint64_t seed = 1;   ///< the sequence is a pure function of (seed, sample index)
  double bandwidth_Hz = 0;  ///< −3 dB frequency; 0 (unlimited) or 0.1 … 1e8 Hz
  double offset_nm = 0;     ///< added to every reading; −1e6 … 1e6 nm
};

/// Checks every field; the error names it as prefix + field (e.g. "drift.thermal_tau_s").
Result<DriftConfig> validate(const DriftConfig& c, const std::string& prefix = {});
/// Checks every field; the error names it as prefix + field (e.g. "noise.sigma_nm").
Result<NoiseConfig> validate(const NoiseConfig& c, const std::string& prefix = {});

/// The drift offset, advanced one sample at a time (exact recursion of the first-order state).
class Drift {
 public:
  /// The drift of c at the sample rate (zero everywhere when disabled).
  Drift(const DriftConfig& c, double sample_rate_Hz);
  /// Back to zero offset at time zero.
  void reset() {
    samples_ = 0;
    thermal_ = 0.0;
  }
  /// Advances one sample; returns the offset at its end, nm.
  double step() {
    ++samples_;
    thermal_ += alpha_ * (target_ - thermal_);
    return offset();
  }
  /// The offset after the last step; the rate part from the sample count, free of round-off.
  double offset() const { return per_sample_ * static_cast<double>(samples_) + thermal_; }

 private:
  double per_sample_ = 0.0, target_ = 0.0, alpha_ = 0.0;
  std::uint64_t samples_ = 0;
  double thermal_ = 0.0;
};

/// A counter-based standard normal generator: sample i is Box–Muller on two uniforms hashed
/// from (seed, i/2) by the splitmix64 finalizer, cos for even i, sin for odd i. No hidden
/// state, no global state: any sample can be regenerated from its index. The seed is hashed
/// first, so that nearby seeds do not give shifted copies of one splitmix64 stream.
class CounterNormal {
 public:
  /// The generator of one seed.
  explicit CounterNormal(std::uint64_t seed) : seed_(mix(seed ^ 0x5DEECE66Dull)) {}
  /// The standard normal sample of index i.
  double operator()(std::uint64_t i) const {
    const std::uint64_t k = i >> 1;
    const double u1 = unit(mix(seed_ + (2 * k + 1) * kGolden));  // (0, 1]: log is finite
    const double u2 = unit(mix(seed_ + (2 * k + 2) * kGolden));
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double phase = 2.0 * std::numbers::pi * u2;
    return (i & 1) ? r * std::sin(phase) : r * std::cos(phase);
  }

 private:
  static constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ull;  // splitmix64's increment
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  static double unit(std::uint64_t z) { return static_cast<double>((z >> 11) + 1) * 0x1.0p-53; }
  std::uint64_t seed_;
};

}  // namespace spmscan
