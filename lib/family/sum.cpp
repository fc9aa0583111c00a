// sum.cpp: the "sum" family — parts added pointwise in α (2020:27 with unit weights).
#include "family/sum.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "family/extremes.hpp"

namespace spmscan {

SumFamily::SumFamily(const FamilyInfo& info, FamilySpec spec,
                     std::vector<std::shared_ptr<const FamilyCurve>> parts)
    : FamilyCurve(info, std::move(spec)), parts_(std::move(parts)) {
  double m = 0.0;
  for (int i = 0; i < 4096; ++i)
    m = std::max(m, std::abs(at(2.0 * std::numbers::pi * i / 4096).y));
  y_scale_ = m > 0.0 ? m : 1.0;
}

Result<std::shared_ptr<const FamilyCurve>> SumFamily::make(const FamilySpec& spec) {
  std::vector<std::shared_ptr<const FamilyCurve>> parts;
  for (std::size_t i = 0; i < spec.parts.size(); ++i) {
    auto p = make_family(spec.parts[i], "/parts/" + std::to_string(i));
    if (!p) return p.error();
    parts.push_back(p.value());
  }
  return of(std::move(parts), spec);
}

std::shared_ptr<const FamilyCurve> SumFamily::of(
    std::vector<std::shared_ptr<const FamilyCurve>> parts, FamilySpec spec) {
  return std::shared_ptr<const FamilyCurve>(
      new SumFamily(*family_by_name("sum"), std::move(spec), std::move(parts)));
}

CurvePoint<double> SumFamily::at(double alpha) const {
  CurvePoint<double> r{0.0, 0.0};
  for (const auto& p : parts_) {
    const CurvePoint<double> q = p->at(alpha);
    r.x += q.x;
    r.y += q.y;
  }
  return r;
}

CurvePoint<Jet> SumFamily::jet_at(double alpha) const {
  CurvePoint<Jet> r{Jet(0.0), Jet(0.0)};
  for (const auto& p : parts_) {
    const CurvePoint<Jet> q = p->jet_at(alpha);
    r.x += q.x;
    r.y += q.y;
  }
  return r;
}

std::vector<AlphaPoint> SumFamily::corners() const {
  // A corner of any part is a corner of the sum (where the slopes do not happen to cancel). A
  // part that jumps at α reports both limits there; the sum then jumps between the sums of the
  // limits, the other parts contributing their value at α to both.
  const double a0 = branch_start(Branch::kAscending);
  const double two_pi = 2.0 * std::numbers::pi;
  auto wrap = [&](double alpha) {
    return a0 + std::fmod(std::fmod(alpha - a0, two_pi) + two_pi, two_pi);
  };
  std::vector<std::vector<AlphaPoint>> lists;
  std::vector<double> alphas;
  for (const auto& p : parts_) {
    lists.push_back(p->corners());
    for (AlphaPoint& c : lists.back()) {
      c.alpha = wrap(c.alpha);
      alphas.push_back(c.alpha);
    }
  }
  std::sort(alphas.begin(), alphas.end());
  alphas.erase(std::unique(alphas.begin(), alphas.end(),
                           [](double u, double v) { return std::abs(u - v) < 1e-12; }),
               alphas.end());
  std::vector<AlphaPoint> out;
  for (double a : alphas) {
    AlphaPoint left{a, 0.0, 0.0}, right{a, 0.0, 0.0};
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const AlphaPoint* first = nullptr;
      const AlphaPoint* last = nullptr;
      for (const AlphaPoint& c : lists[i]) {
        if (std::abs(c.alpha - a) < 1e-12) {
          if (!first) first = &c;
          last = &c;
        }
      }
      if (first) {
        left.x += first->x, left.y += first->y;
        right.x += last->x, right.y += last->y;
      } else {
        const CurvePoint<double> q = parts_[i]->at(a);
        left.x += q.x, left.y += q.y;
        right.x += q.x, right.y += q.y;
      }
    }
    out.push_back(left);
    if (right.x != left.x || right.y != left.y) out.push_back(right);
  }
  return out;
}

bool SumFamily::piecewise_linear() const {
  return std::all_of(parts_.begin(), parts_.end(),
                     [](const auto& p) { return p->piecewise_linear(); });
}

SaturationPoints SumFamily::saturation() const {
  return saturation_by_search(*this);
}

}  // namespace spmscan
