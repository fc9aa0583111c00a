// threshold.hpp: backlash with gain through a threshold element H_r (2020:54–56, Fig. 23).
#pragma once

#include <type_traits>

#include "family/backlash.hpp"
#include "family/family.hpp"
#include "family/pulse.hpp"

namespace spmscan {

/// x = bx·tri_s α, y = 2(by − bx·tanγ)·[H_r(u) − 1/2] + bx·tanγ·tri_s α with
/// u = (a·tanβ·tri_c α + bx·tanγ − by)/((a − bx)·tanβ + bx·tanγ) + tri_s α (2020:54), H_r the
/// real step of front t_f (2020:55–56); at β = 90° t_f = 0 and H_r is the Heaviside step (1/2 at
/// 0, as rect_s). It equals (2020:47) while the step lies in x ≥ 0 (a·tanβ ≥ by − bx·tanγ);
/// otherwise the tri_c kink at x = 0 falls inside the step and adds the kinks of Fig. 23.
class ThresholdFamily final : public FamilyCurve {
 public:
  /// Builds the loop of a validated "threshold" spec; the cross-field rules are those of (47)
  /// with a < bx.
  static Result<std::shared_ptr<const FamilyCurve>> make(const FamilySpec& spec);

  CurvePoint<double> at(double alpha) const override { return eval(alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override { return eval(Jet::variable(alpha)); }
  double branch_start(Branch b) const override;
  double y_scale() const override { return s_.by; }
  /// x turning points, the ends of the step (u = 0, u = t_f; both limits at β = 90°) and the
  /// kinks of u inside the step (Fig. 23).
  std::vector<AlphaPoint> corners() const override;
  bool piecewise_linear() const override { return true; }
  /// (±bx, ±by) at α = ±T/4.
  SaturationPoints saturation() const override;
  /// That of (47) — (2020:87), (2020:88) — while the loop is (47); none with the Fig. 23 kinks.
  std::optional<FamilyArea> area_closed() const override;
  /// t_f (2020:56) and whether the Fig. 23 kinks appear.
  std::vector<DerivedValue> derived() const override;

  /// True when the loop equals (2020:47): no extra kinks.
  bool reproduces_47() const;

  /// x(α), y(α) of (2020:54).
  template <class V>
  CurvePoint<V> eval(V alpha) const {
    const V s = tri_s<V>(alpha);
    const V u = k_ * tri_c<V>(alpha) + offset_ + s;
    return {s_.bx * s, 2.0 * s_.amplitude() * (step(u) - 0.5) + s_.bx * s_.tan_gamma * s};
  }

 private:
  ThresholdFamily(const FamilySpec& spec, BacklashShape s);
  template <class V>
  V step(V u) const;  // H_r (2020:55)
  double u_at(double alpha) const { return k_ * tri_c(alpha) + offset_ + tri_s(alpha); }
  BacklashShape s_;
  double k_, offset_, tf_;  // u = k·tri_c + offset + tri_s; front t_f (2020:56)
};

template <class V>
V ThresholdFamily::step(V u) const {
  double v;
  if constexpr (std::is_same_v<V, Jet>) {
    v = u.v;
  } else {
    v = u;
  }
  if (tf_ == 0.0) return V(v < 0.0 ? 0.0 : (v > 0.0 ? 1.0 : 0.5));
  if (v < 0.0) return V(0.0);
  if (v > tf_) return V(1.0);
  return u * V(1.0 / tf_);
}

}  // namespace spmscan
