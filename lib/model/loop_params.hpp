// loop_params.hpp: the loop parameter object — the project's one schema for a smooth loop.
#pragma once

#include "model/result.hpp"

namespace spmscan {

/// Parameters of a smooth loop of the 1995 model (1995:1) and its 2020 improvements (2020:13).
/// x is the input (drive voltage), y the output (displacement), both in the loop's own units.
/// The JSON keys of the schema are the member names (see docs/loop-schema.md).
struct LoopParams {
  double a = 0.2;            ///< split point: y = 0 at x = ±a (coercivity); a ≥ 0
  double bx = 0.6;           ///< saturation point, x coordinate; bx > 0
  double by = 0.8;           ///< saturation point, y coordinate; by > 0
  int m = 3;                 ///< curvature power of the splitting curve cos^m; odd ≥ 1
  int n = 3;                 ///< type power of sin^n: 1 Leaf, even Crescent, odd ≥ 3 Classical
  double dalpha1_rad = 0.0;  ///< phase shift Δα1 of cos^m (2020:13); tilts at the split point
  double dalpha2_rad = 0.0;  ///< phase shift Δα2 of sin^n (2020:13)
  double dalpha3_rad = 0.0;  ///< phase shift Δα3 of y (2020:13)
  double rotation_theta_rad = 0.0;  ///< tilt by rotation θ, split point kept (2020:14)
  double skew_theta_rad = 0.0;      ///< tilt by skew θ along x (2020:29)
  double skew_kappa_rad = 0.0;      ///< curvature by skew κ along y (2020:30)
  double x0 = 0.0;                  ///< shift of the loop along x, e.g. a bias voltage (1995:5)
  double y0 = 0.0;                  ///< shift of the loop along y, e.g. creep or drift (1995:5)
  int y_power = 1;     ///< k of y = by·sin^k (2020:26): 1 plain, even Bat, odd ≥ 3 Astro
  bool y_abs = false;  ///< y = |by·sin| — the Bat loop of the 1995 paper

  friend bool operator==(const LoopParams&, const LoopParams&) = default;
};

/// Largest m, n and y_power accepted: beyond it the powers underflow to a square wave.
inline constexpr int kMaxPower = 99;
/// Largest |rotation_theta_rad|, |skew_theta_rad|, |skew_kappa_rad|: just short of π/2.
inline constexpr double kMaxTiltRad = 1.5707963267948966 - 1e-6;

/// Loop type by n (1995 Table I).
enum class LoopType { kLeaf, kCrescent, kClassical };

/// The type of a loop: n = 1 Leaf, n even Crescent, n odd ≥ 3 Classical.
constexpr LoopType loop_type(int n) {
  return n == 1 ? LoopType::kLeaf : (n % 2 == 0 ? LoopType::kCrescent : LoopType::kClassical);
}
/// Name of a loop type in the papers' vocabulary: "leaf", "crescent", "classical".
const char* loop_type_name(LoopType t);

/// The corrected â, b̂x of the improved model.
struct CorrectedParams {
  double a_hat;   ///< â
  double bx_hat;  ///< b̂x
};

/// Checks every field and the corrected parameters; the error names the first bad field.
Result<LoopParams> validate(const LoopParams& p);

/// Corrected parameters for any phase shifts (2020:23): x = a at y = 0 and x = bx at y = by.
/// Fails when the phase shifts make the system (2020:22) singular.
Result<CorrectedParams> corrected_params(const LoopParams& p);

/// Δα1 that tilts the loop at the split point by θ (2020:17): Δα1 = −atan(by·tanθ/(m·a)).
double dalpha1_for_tilt(double a, double by, int m, double theta_rad);

}  // namespace spmscan
