// thermal_fit.hpp: the self-heating constants of ThermalModel identified from a calibration
// segment of fast repeated cycles, read through the position sensor only.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "model/result.hpp"
#include "scan/thermal.hpp"

namespace spmscan {

/// The heating segment of a calibration run: fast full cycles of one axis.
struct ThermalSequenceOptions {
  double max_volts = 300.0;   ///< the cycles run between −amplitude·max and +amplitude·max
  double slew_v_per_s = 3e4;  ///< |Δdrive| ≤ this / sample rate
  double sample_rate_hz = 10000.0;  ///< samples per second
  double start_volts = 0.0;         ///< where the drive is when the segment starts
  double amplitude = 1.0;           ///< fraction of max_volts; (0, 1]
  double cycle_hz = 20.0;           ///< cycle rate (lowered to keep within the slew); > 0
  double heat_s = 120.0;            ///< how long the cycles run (whole cycles); 1 … 1e5 s
};

/// The segment: a ramp at the slew limit from start_volts to −amplitude·max, then triangle
/// cycles −A → +A → −A for heat_s; samples [heat_begin, heat_end) are the cycles.
struct ThermalSequence {
  double sample_rate_hz = 0.0;
  double cycle_hz = 0.0;          ///< the cycle rate used
  std::size_t cycle_samples = 0;  ///< samples per cycle
  std::vector<double> drive;      ///< volts per sample
  std::size_t heat_begin = 0, heat_end = 0;
};

/// The segment within the limits; errors name the field ("amplitude", "cycle_hz", …).
Result<ThermalSequence> thermal_sequence(const ThermalSequenceOptions& o);

/// What the fit found. Self-heating moves the loop's centre (the mean sensor reading over a
/// cycle) as a first-order node fed by the loss ∮ x dh of each cycle × the cycle rate
/// (1995:28): c_j = c0 + v·t_j + G·u_j, u_j = a·u_{j−1} + (1 − a)·S_j·f, a = e^{−T/τ} (the
/// exponential discretization of ThermalModel). G is identifiable, not its factors: the
/// config takes β = kBetaPerK, l = kLengthM, R = kResistanceKPerW and puts the rest in
/// joule_per_v_nm, the sign in direction — ThermalModel then gives the same expansion.
struct ThermalFit {
  ThermalAxisConfig axis{};          ///< the constants for ThermalModel (thermal.set x or y)
  double gain_nm_per_v_nm_hz = 0.0;  ///< G: steady expansion per unit of loss rate, signed
  double time_constant_s = 0.0;      ///< τ
  double drift_nm_s = 0.0;           ///< v: the drift the fit separated from the heating
  double loss_v_nm = 0.0;            ///< mean |∮ x dh| per cycle (V·nm)
  double rms_nm = 0.0;               ///< RMS residual of the cycle centres
  int cycles = 0;                    ///< cycles fitted

  static constexpr double kBetaPerK = 1e-5;          ///< β the config takes
  static constexpr double kLengthM = 0.01;           ///< l the config takes
  static constexpr double kResistanceKPerW = 100.0;  ///< R the config takes
};

/// Fits the heating segment [begin, end) of a record — drive (V) and sensor (nm) per sample at
/// `rate` — cut into cycles of `cycle_samples`; the first `skip_cycles` are left out (the
/// memory settles). τ is searched on a log grid in [1 s, 1e5 s] then refined; (c0, v, G) are
/// linear least squares (Eigen) at each τ. Errors name the field ("sensor", "cycle_samples").
Result<ThermalFit> fit_thermal(std::span<const double> drive, std::span<const double> sensor,
                               double rate, std::size_t begin, std::size_t end,
                               std::size_t cycle_samples, int skip_cycles = 2);

}  // namespace spmscan
