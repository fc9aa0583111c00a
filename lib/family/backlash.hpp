// backlash.hpp: the universal backlash-with-gain loop (2020:47–53) behind every loop of Fig. 20.
#pragma once

#include "family/family.hpp"
#include "family/pulse.hpp"

namespace spmscan {

/// The printed equations a loop of (47) is evaluated by: each Fig. 20 loop is (47) restricted,
/// and the paper prints the restricted forms (50), (52), (53) and the older form (46).
enum class BacklashForm {
  kBacklashGain47,  ///< (2020:47–48), the universal form
  kBacklash50,      ///< (2020:50–51), γ = 0
  kRelayGain52,     ///< (2020:52), β = 90°
  kRelay53,         ///< (2020:53), β = 90°, γ = 0
  kTriangle46,      ///< (2020:46): trp_s as tri_s − tri_c, valid when 2by/bx = tanβ + tanγ
};

/// A loop of (47): x = bx·tri_s α, y = (by − bx·tanγ)·trp_s(α − α_a·tanβ/(tanβ − tanγ)) +
/// bx·tanγ·tri_s α. Its ascending branch runs from (−bx, −by) along the lower whisker (slope γ),
/// up the side of slope β through the split point (a, 0), and along the upper whisker to (bx, by).
struct BacklashShape {
  double a;          ///< split point a: y = 0 on the ascending branch at x = a
  double bx;         ///< saturation point, x
  double by;         ///< saturation point, y
  double tan_beta;   ///< tanβ of the side through the split points; +∞ for a relay
  double tan_gamma;  ///< tanγ of the whiskers: > 0 gain, < 0 attenuation
  BacklashForm form = BacklashForm::kBacklashGain47;  ///< the equations evaluated

  /// β = 90°: y jumps at x = ±a (non-ideal relay).
  bool relay() const { return std::isinf(tan_beta); }
  /// by − bx·tanγ: half the height of the jump between the whisker lines y = x·tanγ ± it.
  double amplitude() const { return by - bx * tan_gamma; }
  /// α_a = aT/(4bx) (2020:44): the α where x = bx·tri_s α reaches a.
  double alpha_a() const { return a * kPulsePeriod / (4.0 * bx); }
  /// The trp_s argument shift α_a·tanβ/(tanβ − tanγ) of (2020:47); α_a for a relay.
  double shift() const;
  /// The upper base d of the trp_s pulse (2020:48); T/2 for a relay (rect_s).
  double d() const;
  /// The α where the ascending branch leaves the lower whisker and where it joins the upper one
  /// (equal for a relay: the jump).
  std::pair<double, double> rise() const;
};

/// The cross-field rules of (47) for a shape; errors name the key that breaks them: by > bx·tanγ
/// (`gamma_key`), whiskers of non-negative length, (bx − a)·tanβ ≥ by (`beta_key`, or "a" when β
/// is not a key). An empty key means that key is fixed by the family and not checked.
Result<BacklashShape> check_backlash_shape(const BacklashShape& s, const char* beta_key,
                                           const char* gamma_key);

/// The area of the parallelogram between the whisker lines and the sides of slope β: (2020:87)
/// as printed (its limit at β = 90°), (2020:88) S = 4a·by when γ = 0.
FamilyArea backlash_area(const BacklashShape& s);

/// A loop of (47) or one of its restrictions (2020:46–53, Fig. 20) as a family curve.
class BacklashFamily final : public FamilyCurve {
 public:
  /// Wraps a checked shape with the spec it came from and what the family derived.
  static std::shared_ptr<const FamilyCurve> of(const FamilyInfo& info, FamilySpec spec,
                                               BacklashShape shape,
                                               std::vector<DerivedValue> extra = {});

  CurvePoint<double> at(double alpha) const override { return eval(alpha); }
  CurvePoint<Jet> jet_at(double alpha) const override { return eval(Jet::variable(alpha)); }
  /// Ascending from the lower saturation point α = −T/4, descending from T/4.
  double branch_start(Branch b) const override;
  double y_scale() const override { return shape_.by; }
  std::vector<AlphaPoint> corners() const override;
  bool piecewise_linear() const override { return true; }
  /// (±bx, ±by) at α = ±T/4, where x turns (with γ = 0 the whisker reaches ±by earlier).
  SaturationPoints saturation() const override;
  /// (2020:87) as printed; (2020:88) S = 4a·by when γ = 0.
  std::optional<FamilyArea> area_closed() const override;
  /// d (2020:48), α_a, the trp_s shift, and whatever the family derived (β, γ, bx).
  std::vector<DerivedValue> derived() const override;

  /// The shape it traces.
  const BacklashShape& shape() const { return shape_; }

  /// x(α), y(α) by the shape's printed form.
  template <class V>
  CurvePoint<V> eval(V alpha) const;

 private:
  BacklashFamily(const FamilyInfo& info, FamilySpec spec, BacklashShape shape,
                 std::vector<DerivedValue> extra);
  BacklashShape shape_;
  double shift_, d_;  // trp_s argument shift and upper base (2020:47–48)
  std::vector<DerivedValue> extra_;
};

template <class V>
CurvePoint<V> BacklashFamily::eval(V alpha) const {
  const BacklashShape& s = shape_;
  const V x = s.bx * tri_s<V>(alpha);
  const V whisker = s.bx * s.tan_gamma * tri_s<V>(alpha);
  switch (s.form) {
    case BacklashForm::kBacklashGain47:
      return {x, s.amplitude() * trp_s<V>(alpha - shift_, d_) + whisker};
    case BacklashForm::kBacklash50:
      return {x, s.by * trp_s<V>(alpha - s.alpha_a(), d_)};
    case BacklashForm::kRelayGain52:
      return {x, s.amplitude() * rect_s<V>(alpha - s.alpha_a()) + whisker};
    case BacklashForm::kRelay53:
      return {x, s.by * rect_s<V>(alpha - s.alpha_a())};
    case BacklashForm::kTriangle46: {
      const V u = alpha - shift_ + kPulsePeriod / 8.0;
      return {x, s.amplitude() * (tri_s<V>(u) - tri_c<V>(u)) + whisker};
    }
  }
  return {x, whisker};
}

}  // namespace spmscan
