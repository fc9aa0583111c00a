// segmented.cpp: the family "segmented" — a polygon through k samples of a loop (Fig. 10).
#include "family/segmented.hpp"

#include <cmath>

#include "model/param_check.hpp"

namespace spmscan {

SegmentedFamily::SegmentedFamily(const FamilyInfo& info, FamilySpec spec,
                                 std::shared_ptr<const FamilyCurve> part)
    : FramedCurve(info, std::move(spec)), part_(std::move(part)) {
  const int k = this->spec().get_int("k");
  step_ = kPulsePeriod / k;
  std::vector<double> alphas;
  for (int j = 0; j < k; ++j) {
    alphas.push_back(step_ * j);
    vertices_.push_back(part_->at(step_ * j));
  }
  set_frame(alphas);
}

Result<std::shared_ptr<const FamilyCurve>> SegmentedFamily::make(const FamilySpec& spec) {
  const int k = spec.get_int("k");
  if (k % 2 != 0) {
    return check::bad("k", k, "an even integer ≥ 4",
                      "k intervals of the period T: k/2 segments per branch (2020 §II.B)");
  }
  auto part = make_family(spec.parts.front(), "/parts/0");
  if (!part) return part.error();
  return std::shared_ptr<const FamilyCurve>(
      new SegmentedFamily(*family_by_name("segmented"), spec, part.value()));
}

std::pair<std::size_t, double> SegmentedFamily::locate(double alpha) const {
  const double u = alpha / step_;
  const double j = std::floor(u);
  const double k = static_cast<double>(vertices_.size());
  const double wrapped = j - k * std::floor(j / k);
  return {static_cast<std::size_t>(wrapped), u - j};
}

CurvePoint<double> SegmentedFamily::at(double alpha) const {
  const auto [j, t] = locate(alpha);
  const CurvePoint<double>& p = vertices_[j];
  const CurvePoint<double>& q = vertices_[(j + 1) % vertices_.size()];
  return {p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
}

CurvePoint<Jet> SegmentedFamily::jet_at(double alpha) const {
  const auto [j, t] = locate(alpha);
  const CurvePoint<double>& p = vertices_[j];
  const CurvePoint<double>& q = vertices_[(j + 1) % vertices_.size()];
  const double dx = q.x - p.x, dy = q.y - p.y;
  return {Jet(p.x + t * dx, dx / step_, 0.0), Jet(p.y + t * dy, dy / step_, 0.0)};
}

}  // namespace spmscan
