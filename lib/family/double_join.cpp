// double_join.cpp: the joined loop and the double loops joined at saturation or at x_max.
#include "family/double_join.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "family/extremes.hpp"
#include "family/shifted_solve.hpp"

namespace spmscan {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * kPi;

double wrap(double alpha, double from) {
  return from + std::fmod(std::fmod(alpha - from, kTwoPi) + kTwoPi, kTwoPi);
}

}  // namespace

JoinedLoop::JoinedLoop(const FamilyInfo& info, FamilySpec spec, Layout layout)
    : FamilyCurve(info, std::move(spec)), layout_(std::move(layout)) {
  y_scale_ = std::max(std::abs(at(layout_.upper).y), std::abs(at(layout_.lower).y));
  if (!(y_scale_ > 0.0)) y_scale_ = 1.0;
}

std::shared_ptr<const FamilyCurve> JoinedLoop::of(const FamilyInfo& info, FamilySpec spec,
                                                  Layout layout) {
  return std::shared_ptr<const FamilyCurve>(
      new JoinedLoop(info, std::move(spec), std::move(layout)));
}

const JoinPiece& JoinedLoop::piece(double alpha) const {
  for (const JoinPiece& p : layout_.pieces)
    if (alpha < p.to) return p;
  return layout_.pieces.back();
}

CurvePoint<double> JoinedLoop::at(double alpha) const {
  const double a = wrap(alpha, 0.0);
  const JoinPiece& p = piece(a);
  const CurvePoint<double> q = layout_.parts[p.part]->at(p.k * a + p.phase);
  return {q.x + p.sx, q.y + p.sy};
}

CurvePoint<Jet> JoinedLoop::jet_at(double alpha) const {
  const double a = wrap(alpha, 0.0);
  const JoinPiece& p = piece(a);
  const CurvePoint<Jet> q = layout_.parts[p.part]->jet_at(p.k * a + p.phase);
  // d/dα of part(k·α + phase): the part's derivatives times k and k².
  return {Jet(q.x.v + p.sx, p.k * q.x.d, p.k * p.k * q.x.dd),
          Jet(q.y.v + p.sy, p.k * q.y.d, p.k * p.k * q.y.dd)};
}

double JoinedLoop::branch_start(Branch b) const {
  return b == Branch::kAscending ? layout_.lower : layout_.upper;
}

std::vector<double> JoinedLoop::joins() const {
  std::vector<double> out;
  for (const JoinPiece& p : layout_.pieces)
    out.push_back(p.from);
  return out;
}

std::vector<AlphaPoint> JoinedLoop::corners() const {
  std::vector<double> alphas = joins();
  for (const JoinPiece& p : layout_.pieces) {
    // Every α of the stretch where its line k·α + phase meets a corner of the part (mod 2π).
    const double t0 = std::min(p.k * p.from, p.k * p.to) + p.phase;
    const double t1 = std::max(p.k * p.from, p.k * p.to) + p.phase;
    for (const AlphaPoint& c : layout_.parts[p.part]->corners())
      for (double t = wrap(c.alpha, t0); t < t1; t += kTwoPi) {
        const double a = (t - p.phase) / p.k;
        if (a >= p.from && a < p.to) alphas.push_back(a);
      }
  }
  const double a0 = branch_start(Branch::kAscending);
  for (double& a : alphas)
    a = wrap(a, a0);
  std::sort(alphas.begin(), alphas.end());
  alphas.erase(std::unique(alphas.begin(), alphas.end(),
                           [](double u, double v) { return std::abs(u - v) < 1e-12; }),
               alphas.end());
  std::vector<AlphaPoint> out;
  for (double a : alphas) {
    const CurvePoint<double> q = at(a);
    out.push_back({a, q.x, q.y});
  }
  return out;
}

bool JoinedLoop::piecewise_linear() const {
  return std::all_of(layout_.parts.begin(), layout_.parts.end(),
                     [](const auto& p) { return p->piecewise_linear(); });
}

SaturationPoints JoinedLoop::saturation() const {
  const CurvePoint<double> u = at(layout_.upper), l = at(layout_.lower);
  return {{layout_.upper, u.x, u.y}, {layout_.lower, l.x, l.y}};
}

Result<std::vector<std::shared_ptr<const FamilyCurve>>> build_parts(const FamilySpec& spec) {
  std::vector<std::shared_ptr<const FamilyCurve>> parts;
  for (std::size_t i = 0; i < spec.parts.size(); ++i) {
    auto p = make_family(spec.parts[i], "/parts/" + std::to_string(i));
    if (!p) return p.error();
    parts.push_back(p.value());
  }
  return parts;
}

namespace {

// Sub-loop 1 is the part moved so that its point at α = from sits at the origin, traced
// forwards; sub-loop 2 the part moved so that its point at `to` sits there, forwards ("0",
// 2020:62, 65) or backwards ("8", 2020:63, 66). With from = α_b − π, to = α_b these are the
// first forms of (2020:62–63); with α_max those of (2020:65–66).
std::vector<JoinPiece> double_pieces(const FamilyCurve& part, double to, bool self_intersecting) {
  const CurvePoint<double> p1 = part.at(to - kPi), p2 = part.at(to);
  return {{0.0, kPi, 0, 2.0, to - kPi, -p1.x, -p1.y},
          {kPi, kTwoPi, 0, self_intersecting ? -2.0 : 2.0, to, -p2.x, -p2.y}};
}

}  // namespace

Result<std::shared_ptr<const FamilyCurve>> make_double_saturation(const FamilySpec& spec) {
  auto parts = build_parts(spec);
  if (!parts) return parts.error();
  const FamilyCurve& part = *parts->front();
  // The part's own saturation α (π/2 − Δα3 for a smooth loop, T/8-shifted for (2020:31)).
  const double join = part.saturation().upper.alpha;
  JoinedLoop::Layout layout{
      parts.value(),
      double_pieces(part, join, spec.get("self_intersecting") != 0.0),
      kPi / 2.0,
      1.5 * kPi,
      2,
      {{"alpha_b_rad", join, "the part's α at its saturation point b, where it is joined"}}};
  return JoinedLoop::of(*family_by_name("double_saturation"), spec, std::move(layout));
}

namespace {

// α_max of the part: the largest x over a sampled period and its corners, refined to
// dx/dα = 0 (2020:64) where x is smooth there.
double alpha_xmax(const FamilyCurve& part) {
  const double a0 = part.branch_start(Branch::kAscending);
  const double step = 2.0 * kPi / kExtremeSamples;
  double best = a0, xbest = -INFINITY;
  for (int i = 0; i < kExtremeSamples; ++i) {
    const double a = a0 + step * i, x = part.at(a).x;
    if (x > xbest) best = a, xbest = x;
  }
  for (const AlphaPoint& c : part.corners())
    if (c.x > xbest) best = c.alpha, xbest = c.x;
  const auto slope = [&](double a) { return part.jet_at(a).x.d; };
  if (const auto r = solve_scalar(slope, best - step, best + step, 8))
    if (part.at(*r).x >= xbest) return *r;
  return best;
}

}  // namespace

Result<std::shared_ptr<const FamilyCurve>> make_double_xmax(const FamilySpec& spec) {
  auto parts = build_parts(spec);
  if (!parts) return parts.error();
  const FamilyCurve& part = *parts->front();
  const double am = alpha_xmax(part);
  const FamilyInfo& info = *family_by_name("double_xmax");
  JoinedLoop::Layout layout{parts.value(),
                            double_pieces(part, am, spec.get("self_intersecting") != 0.0),
                            kPi / 2.0,
                            1.5 * kPi,
                            2,
                            {{"alpha_max_rad", am, "α_max: dx/dα = 0 where x is largest (2020:64)"},
                             {"x_max", part.at(am).x, "x_max = x(α_max) of the part"}}};
  // The highest and lowest points are where the moved sub-loops peak: find them on the curve.
  const SaturationPoints s = saturation_by_search(*JoinedLoop::of(info, spec, layout));
  layout.upper = s.upper.alpha;
  layout.lower = s.lower.alpha;
  return JoinedLoop::of(info, spec, std::move(layout));
}

}  // namespace spmscan
