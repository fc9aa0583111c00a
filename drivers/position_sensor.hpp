// position_sensor.hpp: the sim's displacement sensor — first-order bandwidth, offset and
// Gaussian noise on the true displacement, deterministic from a seed and the sample index.
#pragma once

#include <cstdint>

#include "drivers/driver_options.hpp"
#include "sim/disturbance.hpp"

namespace spmscan {

/// The sensor's options ("sensor": {...} under the sim's options). Bounds are the public
/// constants below, documented in drivers/README.md.
struct SensorOptions {
  double noise_nm_rms = 0.05;  ///< white noise of the reading, standard deviation
  double bandwidth_hz = 10e3;  ///< −3 dB frequency of the first-order response
  double offset_nm = 0.0;      ///< added to every reading
  std::uint64_t seed = 1;      ///< noise sequence: a pure function of (seed, axis, sample)
};
inline constexpr double kMaxSensorNoiseNm = 1e3;
inline constexpr double kMinSensorBandwidthHz = 1e-1, kMaxSensorBandwidthHz = 1e8;
inline constexpr double kMaxSensorOffsetNm = 1e6;

/// Reads the "sensor" object of options (absent keeps the defaults); the error names the field
/// as driver.options.sensor.<key>.
driver_options::Check read_sensor(const nlohmann::json& options, SensorOptions* out);

/// One axis of the sensor: reading[k] = lowpass(true)[k] + offset + σ·n(seed, axis, k), the
/// low-pass the exact discretization of 1/(1 + s/ω_c) for a drive held over each sample:
/// y[k] = y[k−1] + a·(x[k] − y[k−1]), a = 1 − exp(−ω_c/f_s). step() never allocates.
class PositionSensor {
 public:
  PositionSensor() : normal_(1) {}
  /// The sensor of axis `axis` (0 = X, 1 = Y: independent noise) at the sample rate.
  PositionSensor(const SensorOptions& o, int axis, double sample_rate_hz);
  /// The filter at rest at true_nm (a sensor that has been reading it for long).
  void reset(double true_nm) noexcept { state_ = true_nm; }
  /// The reading of engine sample `index` whose true displacement is true_nm.
  double step(double true_nm, std::uint64_t index) noexcept {
    state_ += a_ * (true_nm - state_);
    return state_ + offset_ + (sigma_ == 0.0 ? 0.0 : sigma_ * normal_(index));
  }

 private:
  CounterNormal normal_;
  double a_ = 1.0, offset_ = 0.0, sigma_ = 0.0, state_ = 0.0;
};

}  // namespace spmscan
