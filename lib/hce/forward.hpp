// forward.hpp: the identified forward model — drive → displacement through the HCE's own laws.
#pragma once

#include <cmath>
#include <optional>
#include <span>

#include "hce/creep.hpp"
#include "hce/inverse.hpp"
#include "hce/memory.hpp"
#include "hce/minor_law.hpp"
#include "model/loop.hpp"

namespace spmscan {

/// What the HCE assumes the scanner does, run forwards so that a model can be judged on records
/// it was not fitted to: the limit cycle, the minor-loop law of HceOptions with the same
/// TurningPointMemory rule as the HCE, mirrored (turning points where the drive reverses), and
/// optionally creep (y = h + creep, the mirror of CreepModel::compensate). forward(HCE(y)) = y
/// up to the root solve's tolerance. After make() no call allocates.
class HceForward {
 public:
  /// The forward model of a loop (closed form: odd n, y harmonic or root-solved) under options,
  /// with creep when given. Errors name the field.
  static Result<HceForward> make(const Loop& loop, const HceOptions& options = {},
                                 const std::optional<CreepParams>& creep = std::nullopt);

  /// Re-initializes the memory at the saturation point `at` (−1 lower, +1 upper); the creep,
  /// if any, rests there.
  void reset(double at);

  /// Displacement for one drive sample.
  double step(double x);

  /// Displacements for a record of drives: y[i] = step(x[i]). Returns the count written.
  std::size_t run(std::span<const double> x, std::span<double> y);

  const TurningPointMemory& memory() const { return memory_; }  ///< in (drive, displacement)
  /// The relative amplitude bx*/bx of the branch the last drive lies on: its drive span over the
  /// limit cycle's (1 on the limit cycle).
  double branch_amplitude() const {
    const MemoryBranch& b = memory_.branch();
    return b.major ? 1.0 : std::abs(b.to.y - b.from.y) / drive_span_;
  }

 private:
  HceForward(const HceInverse& inv, TurningPointMemory mem, const HceOptions& opt);
  void refresh_map();
  double hysteretic(double x);

  HceInverse inverse_;
  TurningPointMemory memory_;  // mirrored: TurningPoint{x: displacement, y: drive}
  HceOptions options_;
  detail::LimitCycleEnds ends_{};
  detail::HceBranchMap map_{};
  double u_lo_ = 0, u_hi_ = 0;  // X(−1), X(1) of the current map
  std::uint64_t map_version_ = ~0ull;
  double h_prev_ = 0.0;
  double drive_span_ = 1.0;  // upper minus lower saturation drive
  std::optional<CreepModel> creep_;
};

}  // namespace spmscan
