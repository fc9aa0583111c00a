// composite.hpp: arithmetic on loops — weighted sums of powers of loops (2020:27).
#pragma once

#include <vector>

#include "model/loop.hpp"

namespace spmscan {

/// One term of (2020:27): A·x_i(α)^k and B·y_i(α)^l of a loop i.
struct CompositeTerm {
  LoopParams loop;        ///< the loop x_i, y_i
  double x_weight = 1.0;  ///< A_i
  int x_power = 1;        ///< k_i ≥ 1 (usually odd)
  double y_weight = 1.0;  ///< B_i
  int y_power = 1;        ///< l_i ≥ 1 (usually odd)

  friend bool operator==(const CompositeTerm&, const CompositeTerm&) = default;
};

/// x̄(α) = Σ A_i·x_i^{k_i}(α), ȳ(α) = Σ B_i·y_i^{l_i}(α) (2020:27): loops of different types may
/// be added, e.g. a Leaf and a Classical loop to tilt the Classical one (2020 Fig. 7, eq. 28).
class CompositeLoop final : public Curve {
 public:
  /// Validates every term (errors name the field as terms[i].field) and builds the sum.
  static Result<CompositeLoop> make(const std::vector<CompositeTerm>& terms);
  static constexpr std::size_t kMaxTerms = 16;  ///< most terms of a composite (fewest 1)

  const std::vector<CompositeTerm>& terms() const { return terms_; }  ///< the terms as given

  /// x̄(α), ȳ(α) for T = double or T = Jet.
  template <class T>
  CurvePoint<T> eval(T alpha) const {
    CurvePoint<T> r{T(0.0), T(0.0)};
    for (std::size_t i = 0; i < loops_.size(); ++i) {
      const CurvePoint<T> p = loops_[i].eval(alpha);
      r.x += terms_[i].x_weight * ipow(p.x, terms_[i].x_power);
      r.y += terms_[i].y_weight * ipow(p.y, terms_[i].y_power);
    }
    return r;
  }

  CurvePoint<double> at(double alpha) const override { return eval(alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override { return eval(Jet::variable(alpha)); }
  /// The branches of the first term's loop.
  double branch_start(Branch b) const override { return loops_.front().branch_start(b); }
  /// max over α of |ȳ| (sampled), the output scale of the sum.
  double y_scale() const override { return y_scale_; }

 private:
  CompositeLoop(std::vector<CompositeTerm> terms, std::vector<Loop> loops);
  std::vector<CompositeTerm> terms_;
  std::vector<Loop> loops_;
  double y_scale_ = 1.0;
};

}  // namespace spmscan
