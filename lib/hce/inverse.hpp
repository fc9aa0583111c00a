// inverse.hpp: the hysteresis compensation element's inverse — displacement to drive (1995:8),
// in closed form for smooth loops and by a branch table for the other families.
#pragma once

#include <cmath>
#include <cstdint>
#include <span>

#include "hce/branch_table.hpp"
#include "model/loop.hpp"

namespace spmscan {

/// Outcome of inverting one target: inside the loop's output range, or clamped to its end.
enum class HceStatus : std::uint8_t {
  kOk = 0,           ///< the target lies within [−by, by] about y0
  kClampedLow = 1,   ///< below −by: the drive of the lower saturation point was returned
  kClampedHigh = 2,  ///< above +by: the drive of the upper saturation point was returned
};

/// The inverse of a loop: displacement y and direction → drive x. With σ = sin(α + Δα3),
/// c = ±√(1 − σ²) by branch, C1 = c·cos(Δα1−Δα3) − σ·sin(Δα1−Δα3) and
/// S2 = σ·cos(Δα2−Δα3) + c·sin(Δα2−Δα3), x = â·C1^m + b̂x·S2^n + t·(σ − σⁿ) + x0 (model-notes §3).
/// Fast path — every loop whose y is by·σ + y0 (phase shifts, phase-shift tilt (2020:17), skew
/// (2020:29), shift): σ = (y − y0)/by, one square root and no trigonometric call per sample.
/// Slow path — tilt by rotation (2020:14), skew with curvature (2020:30) and Astro loops (2020:26,
/// odd k), whose y is a polynomial u(σ) = σ^k + τ·(σ − σⁿ) in σ: σ is found by a safeguarded
/// Newton iteration on [−1, 1] (about 5 iterations), still without a trigonometric call.
/// Table mode — every other family (BranchTable): X = U(s) + dir·Sp(s) with the unsplit curve
/// U = (X_asc + X_desc)/2 and the splitting curve Sp = (X_asc − X_desc)/2, one lookup per branch.
class HceInverse {
 public:
  /// Precomputes the coefficients; fails, naming the field and saying why, for loops whose y is
  /// not one-to-one in σ (Bat loops, |y|, a tilt strong enough to fold y over).
  static Result<HceInverse> make(const Loop& loop);
  /// The inverse by a branch table: s = (y − y0)/by over the table's range, x0 = 0 (the table
  /// holds the drives themselves). The inverse views `table`, which must outlive it (HceAxis
  /// owns the table of its inverse); the closed form carries none.
  static HceInverse from_table(const BranchTable& table);
  /// Views `table` instead: a copy of this inverse's table (same contents), e.g. one in storage
  /// preallocated for the RT thread. Tabulated inverses only.
  void view_table(const BranchTable* table) { table_ = table; }

  /// True for the fast path (y harmonic), false when σ is root-solved or tabulated.
  bool closed_form() const { return !slow_ && !tabulated_; }
  /// True in table mode.
  bool tabulated() const { return tabulated_; }
  /// The branch table (an empty one unless tabulated()).
  const BranchTable& table() const { return table_ ? *table_ : empty_table(); }

  /// σ for the normalized output s = (y − y0)/by ∈ [−1, 1] (s itself on the fast path; closed
  /// form only).
  double sigma_of(double s) const {
    s = s < -1.0 ? -1.0 : (s > 1.0 ? 1.0 : s);
    return slow_ ? solve_sigma(s) : s;
  }

  /// Drive for the normalized target s ∈ [−1, 1] on the branch of direction dir (+1 ascending,
  /// −1 descending), without the shift x0. s outside [−1, 1] is clamped. split_weight w scales
  /// the splitting curve â·C1^m about its chord between the saturation points,
  /// w·â·C1^m + (1 − w)·â·L(s), so that the branch still ends where it did: w = 1 is the loop
  /// itself; minor loops use w < 1 to be thinner than the scaled limit cycle (HceOptions). In
  /// table mode the same weight applies to Sp about its chord between Sp(−1) and Sp(1).
  double drive_unit(double s, double dir, double split_weight = 1.0) const {
    if (tabulated_) return table_unit(s, dir, split_weight);
    s = sigma_of(s);
    const double r = 1.0 - s * s;
    const double c = dir * std::sqrt(r > 0.0 ? r : 0.0);
    const double c1 = c * cos13_ - s * sin13_;
    const double s2 = s * cos23_ + c * sin23_;
    double p1 = 1.0, p2 = 1.0, pn = 1.0;
    for (int k = 0; k < m_; ++k)
      p1 *= c1;
    for (int k = 0; k < n_; ++k)
      p2 *= s2;
    for (int k = 0; k < n_; ++k)
      pn *= s;
    const double chord = 0.5 * (1.0 - s) * split_lo_ + 0.5 * (1.0 + s) * split_hi_;
    return a_hat_ * (split_weight * p1 + (1.0 - split_weight) * chord) + bx_hat_ * p2 +
           tilt_ * (s - pn);
  }

  /// Drive for the target y on the branch of direction dir; status says whether y was clamped.
  double drive(double y, double dir, HceStatus* status = nullptr) const {
    const double s = (y - y0_) * inv_by_;
    if (status)
      *status =
          s < -1.0 ? HceStatus::kClampedLow : (s > 1.0 ? HceStatus::kClampedHigh : HceStatus::kOk);
    return drive_unit(s, dir) + x0_;
  }

  /// The same as drive_unit for a block: x[i] = drive_unit(s[i], dir[i], w[i]) (w empty: 1).
  /// Bit-identical to the single-sample call; written as passes over the block so that the
  /// compiler vectorizes it.
  void drive_unit_block(std::span<const double> s, std::span<const double> dir, std::span<double> x,
                        std::span<const double> split_weight = {}) const;

  /// Drive at the saturation point of direction dir: the end of the ascending (+1) or descending
  /// (−1) branch, i.e. x at y = y0 ± by. (In table mode the other branch may begin elsewhere at
  /// the same y: a backlash's dead band.)
  double saturation_drive(double dir) const { return drive_unit(dir, dir) + x0_; }

  double by() const { return by_; }  ///< the loop's by
  double x0() const { return x0_; }  ///< the loop's x shift
  double y0() const { return y0_; }  ///< the loop's y shift

 private:
  HceInverse() = default;
  double solve_sigma(double s) const;
  double table_unit(double s, double dir, double w) const {
    s = s < -1.0 ? -1.0 : (s > 1.0 ? 1.0 : s);
    const double xa = table_->ascending(s), xd = table_->descending(s);
    const double unsplit = 0.5 * (xa + xd), split = 0.5 * (xa - xd);
    const double chord = 0.5 * (1.0 - s) * split_lo_ + 0.5 * (1.0 + s) * split_hi_;
    return unsplit + dir * (w * split + (1.0 - w) * chord);
  }
  bool slow_ = false;
  double tau_y_ = 0;  // tilt of y over by: u(σ) = σ^k + τ·(σ − σⁿ)
  int k_ = 1;         // y_power
  double a_hat_ = 0, bx_hat_ = 0, tilt_ = 0;
  double split_lo_ = 0, split_hi_ = 0;  // C1^m (table: Sp) at s = −1 and s = +1 (c = 0 there)
  double cos13_ = 1, sin13_ = 0, cos23_ = 1, sin23_ = 0;
  double by_ = 1, inv_by_ = 1, x0_ = 0, y0_ = 0;
  int m_ = 1, n_ = 1;
  bool tabulated_ = false;
  const BranchTable* table_ = nullptr;  // viewed, not owned (table mode only)
  static const BranchTable& empty_table();
};

}  // namespace spmscan
