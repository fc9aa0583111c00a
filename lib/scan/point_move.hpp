// point_move.hpp: vector access to a surface point — a move at set speed along a fixed approach.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "model/result.hpp"
#include "scan/window.hpp"

namespace spmscan {

/// A move of the tip, in sample coordinates (nm), to a target point. The last `approach_nm` of
/// the path always run along the fixed direction `approach_rad` (e.g. 0: travelling towards +x),
/// whatever the start, so that every axis arrives on the same hysteresis branch and the
/// position is repeatable (the approach first overshoots to the approach start when needed).
/// After arrival the target is held for `settle_s` for creep to settle.
struct PointMoveConfig {
  AxisNm from{};                ///< start point, sample coordinates (nm)
  AxisNm to{};                  ///< target point, sample coordinates (nm)
  double speed_nm_s = 1000.0;   ///< tip speed along the path, > 0
  double approach_rad = 0.0;    ///< direction of travel on the final approach
  double approach_nm = 50.0;    ///< length of the final approach, ≥ 0 (0: straight move)
  double settle_s = 0.0;        ///< hold at the target after arrival, ≥ 0
  double sample_rate_hz = 1e5;  ///< output samples per second

  static constexpr double kMaxSpeedNmS = 1e12;   ///< speed_nm_s, highest
  static constexpr double kMaxSettleS = 3600.0;  ///< settle_s, longest: an hour of creep
};

/// A validated move: the path is a polyline (start → approach start → target) sampled at
/// constant speed; fill() is closed-form in the sample index and never allocates. With the
/// approach direction d = (cos, sin)(approach_rad), the approach start is
/// A = to − approach_nm·d, the path length L = |A − from| + approach_nm, and sample i lies at
/// arc length s = i·L/n, n = path_samples() = ⌈L·sample_rate_hz/speed_nm_s⌉: on the first leg
/// at from + (A − from)·s/|A − from|, on the approach at to − d·(L − s), and exactly at `to`
/// from sample n on. A start already on the approach line behind A makes the legs one line.
class PointMove {
 public:
  /// Validates; the error names the offending field.
  static Result<PointMove> make(const PointMoveConfig& c);

  /// Fills sample-coordinate points from sample index `*index` on, advancing it; returns the
  /// count written (min of the spans), holding the target after the end of the path.
  std::size_t fill(std::uint64_t* index, std::span<double> x_nm, std::span<double> y_nm) const;

  std::uint64_t path_samples() const;   ///< samples until arrival at the target
  std::uint64_t total_samples() const;  ///< samples until the settle time has passed too
  /// Bounding box of the path (sample coordinates), for the voltage check.
  AxisBox box() const;
  const PointMoveConfig& config() const { return cfg_; }  ///< the validated configuration

 private:
  PointMove() = default;
  PointMoveConfig cfg_{};
  AxisNm dir_{};                                                 // d, the unit approach direction
  AxisNm approach_start_{};                                      // A
  double first_leg_nm_ = 0.0, length_nm_ = 0.0, step_nm_ = 0.0;  // |A − from|, L, L/n
  std::uint64_t path_samples_ = 0, total_samples_ = 0;
};

}  // namespace spmscan
