// triple_saturation.cpp: (2020:73) for any two loops, with the tangent angles of (2020:74).
#include "family/triple_saturation.hpp"

#include <cmath>
#include <numbers>

#include "family/double_join.hpp"
#include "model/loop.hpp"

namespace spmscan {

namespace {

constexpr double kPi = std::numbers::pi;

// γ = atan(by / (n·bx)) of a smooth loop (2020:74): the tangent of the unsplit loop at b.
void add_gamma(std::vector<DerivedValue>& out, const FamilyCurve& part, const char* key,
               const char* meaning) {
  if (const Loop* loop = part.smooth_loop()) {
    const LoopParams& p = loop->params();
    out.push_back({key, std::atan(p.by / (p.n * p.bx)) * 180.0 / kPi, meaning});
  }
}

}  // namespace

Result<std::shared_ptr<const FamilyCurve>> make_triple_saturation(const FamilySpec& spec) {
  auto parts = build_parts(spec);
  if (!parts) return parts.error();
  const FamilyCurve& centre = *parts->at(0);
  const FamilyCurve& outer = *parts->at(1);
  const double cu = centre.saturation().upper.alpha, ou = outer.saturation().upper.alpha;
  const double k = spec.get("self_intersecting") != 0.0 ? -3.0 : 3.0;
  // The centre's ascending branch over [0, π/3), its descending over [π, 4π/3) (3α − π/2 of
  // 2020:73 with the part's own saturation α); between them the outer loop moved so that it
  // starts and ends at the centre's saturation point b1, then at −b1 (the translated form of
  // (2020:73): it equals the paper's point reflection −x2 for loops symmetric about the origin).
  const CurvePoint<double> b1 = centre.at(cu), b1_low = centre.at(cu + kPi);
  const CurvePoint<double> o_low = outer.at(ou - kPi), o_up = outer.at(ou);
  std::vector<JoinPiece> pieces{
      {0.0, kPi / 3.0, 0, 3.0, cu - kPi, 0.0, 0.0},
      {kPi / 3.0, kPi, 1, k, ou, b1.x - o_low.x, b1.y - o_low.y},
      {kPi, 4.0 * kPi / 3.0, 0, 3.0, cu - kPi, 0.0, 0.0},
      {4.0 * kPi / 3.0, 2.0 * kPi, 1, k, ou, b1_low.x - o_up.x, b1_low.y - o_up.y}};
  std::vector<DerivedValue> derived{
      {"alpha_b1_rad", cu, "the centre loop's α at its saturation point b1"},
      {"alpha_b2_rad", ou, "the outer loop's α at its saturation point b2"}};
  add_gamma(derived, centre, "gamma1_deg", "tangent γ1 of the unsplit centre loop at b1 (2020:74)");
  add_gamma(derived, outer, "gamma2_deg", "tangent γ2 of the unsplit outer loops at b2 (2020:74)");
  JoinedLoop::Layout layout{
      parts.value(), std::move(pieces), 2.0 * kPi / 3.0, 5.0 * kPi / 3.0, 3, std::move(derived)};
  return JoinedLoop::of(*family_by_name("triple_saturation"), spec, std::move(layout));
}

}  // namespace spmscan
