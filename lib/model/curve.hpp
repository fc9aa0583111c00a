// curve.hpp: the interface every closed parametric loop offers to the numeric property code.
#pragma once

#include "model/jet.hpp"

namespace spmscan {

/// A point of a parametric curve; T is double or Jet (then with dα derivatives).
template <class T>
struct CurvePoint {
  T x;  ///< input coordinate (drive)
  T y;  ///< output coordinate (displacement)
};

/// The two branches of a loop: α increasing runs counter-clockwise, ascending = lower branch.
enum class Branch { kAscending, kDescending };

/// A closed curve x(α), y(α) of period 2π. Offline analysis (properties, Fourier, plotting) works
/// through this interface; the per-sample paths use the concrete types directly.
class Curve {
 public:
  virtual ~Curve() = default;
  /// x(α), y(α).
  virtual CurvePoint<double> at(double alpha) const = 0;
  /// x(α), y(α) with first and second derivatives in α.
  virtual CurvePoint<Jet> jet_at(double alpha) const = 0;
  /// α where branch b begins; each branch spans π of α (ascending starts at y = −by).
  virtual double branch_start(Branch b) const = 0;
  /// The output scale by, used to normalize errors (2020:90).
  virtual double y_scale() const = 0;
};

}  // namespace spmscan
