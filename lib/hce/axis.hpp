// axis.hpp: the HCE of one scanner axis — the loop's inverse plus minor-loop memory.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "family/family.hpp"
#include "hce/inverse.hpp"
#include "hce/memory.hpp"
#include "hce/minor_law.hpp"

namespace spmscan {

/// What one block of compensation met.
struct HceBlockReport {
  std::uint32_t clamped_low = 0;   ///< samples below the compensable range (driven to saturation)
  std::uint32_t clamped_high = 0;  ///< samples above it
  std::uint32_t reversals = 0;     ///< turning points met (branch changes of the memory)
};

namespace detail {

/// Everything of an HceAxis but the ownership of its branch table: trivially copyable, so
/// that the RT thread copies it without touching a reference count (HceAxis::copy_rt).
struct HceAxisState {
  HceInverse inverse_;
  TurningPointMemory memory_;
  HceOptions options_;
  HceBranchMap map_{};
  std::uint64_t map_version_ = ~0ull;
  double x_unit_lo_ = 0, x_unit_hi_ = 0;  // unit drives at the lower, upper saturation points
  double s_prev_ = -1.0;
  HceBranchMap map_prev_{};
  double drive_min_ = 0, drive_max_ = 0;
};

}  // namespace detail

/// Desired displacement → drive voltage for one axis, following the motion's history: each
/// target is inverted on the branch the TurningPointMemory says it lies on. The memory begins at
/// a saturation point (compulsory correction, 1995 end of §III) — call reset() after driving
/// the scanner there. Per-sample work has no allocation, no trigonometric call and no branch on
/// data except at reversals. A branch runs from the turning point it starts at to the one it
/// closes on as the major branch of its direction scaled between the saturation drives; where
/// the major branches begin apart (a backlash's dead band) the drive jumps that gap, scaled, at
/// the reversal.
///
/// Storage: a closed-form axis is 1.5 KiB (mostly the turning-point stack). A tabulated one
/// (make(FamilyCurve)) keeps its BranchTable (20 KiB) on the heap, shared by its copies; copying
/// such an axis counts a reference, so the RT thread uses copy_rt() into a table it preallocated
/// instead.
class HceAxis : private detail::HceAxisState {
 public:
  /// The HCE of a loop; fails for loops it cannot invert in closed form (y not harmonic) and for
  /// Crescent loops (even n), whose branches are not one-to-one in x.
  static Result<HceAxis> make(const Loop& loop, const HceOptions& options = {});
  /// What make(loop) refuses, without building the axis (no 8k-sample scan of the branches):
  /// for a validator that only needs the answer.
  static Result<bool> invertible(const Loop& loop);
  /// The HCE of a loop of any family: a double or triple loop refused (field "family"), a smooth
  /// loop by the closed form (bit-identical to make(Loop)), any other by a BranchTable
  /// (refused, saying where, when its branches are not one-to-one).
  static Result<HceAxis> make(const FamilyCurve& c, const HceOptions& options = {});

  /// Becomes a copy of src without allocating, freeing or counting a reference (the RT thread's
  /// copy): a tabulated src's table is copied into *table_storage, which this axis then views
  /// and which must outlive its use (nullptr will do for a closed-form src). The table this axis
  /// owned before, if any, stays owned (released when this axis is destroyed or assigned).
  void copy_rt(const HceAxis& src, BranchTable* table_storage);

  /// Re-initializes the memory at the saturation point `at` (−1 lower, +1 upper).
  void reset(double at);

  /// Drive for one target displacement; the status says whether it was clamped.
  double drive(double y, HceStatus* status = nullptr);

  /// Drives for a block of targets: x[i] equals what drive(y[i]) would give, bit for bit.
  HceBlockReport drive_block(std::span<const double> y, std::span<double> x);

  const TurningPointMemory& memory() const { return memory_; }  ///< the minor-loop history
  /// The branch the last target lies on as a map onto the major loop: drive() gives
  /// x_off + kx·inverse().drive_unit(s_off + s_gain·y, dir, w) for every y along it.
  struct BranchMap {
    double dir, s_gain, s_off, kx, x_off, w;  ///< see BranchMap
  };
  /// The current branch map (after reset() or the last drive()); for offline range checks.
  BranchMap branch_map() const {
    return {map_.dir, map_.s_gain, map_.s_off, map_.kx, map_.x_off, map_.w};
  }
  const HceInverse& inverse() const { return inverse_; }          ///< the major-loop inverse
  double y_min() const { return inverse_.y0() - inverse_.by(); }  ///< lowest compensable target
  double y_max() const { return inverse_.y0() + inverse_.by(); }  ///< highest compensable target
  /// Lowest and highest drive the limit cycle needs — beyond ±bx for m = 1 near saturation.
  double drive_min() const { return drive_min_; }
  double drive_max() const { return drive_max_; }  ///< see drive_min()

 private:
  using Map = detail::HceBranchMap;
  HceAxis(const HceInverse& inv, TurningPointMemory mem, const HceOptions& opt);
  void refresh_map();
  const Map& step(double y, double* s_out);

  std::shared_ptr<const BranchTable> table_;  // what inverse_ views (tabulated, not RT copies)
};

}  // namespace spmscan
