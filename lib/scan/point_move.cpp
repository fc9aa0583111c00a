// point_move.cpp: validation and the closed-form sampling of a move with a fixed final approach.
#include "scan/point_move.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "model/param_check.hpp"

namespace spmscan {
namespace {

using check::bad;
using check::within;

constexpr double kMaxSamples = 9e15;  // below 2^53: sample indices stay exact in doubles

}  // namespace

Result<PointMove> PointMove::make(const PointMoveConfig& c) {
  const struct {
    const char* field;
    double value;
  } points[] = {{"from.x", c.from.x}, {"from.y", c.from.y}, {"to.x", c.to.x}, {"to.y", c.to.y}};
  for (const auto& p : points) {
    if (!within(p.value, -kMaxNm, kMaxNm)) return bad(p.field, p.value, "−1e9 … 1e9 nm");
  }
  if (!(c.speed_nm_s > 0.0 && c.speed_nm_s <= 1e12))
    return bad("speed_nm_s", c.speed_nm_s, "0 < speed_nm_s ≤ 1e12 nm/s");
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (!within(c.approach_rad, -kTwoPi, kTwoPi))
    return bad("approach_rad", c.approach_rad, "−2π … 2π rad");
  if (!within(c.approach_nm, 0.0, kMaxNm)) return bad("approach_nm", c.approach_nm, "0 … 1e9 nm");
  if (!within(c.settle_s, 0.0, PointMoveConfig::kMaxSettleS))
    return bad("settle_s", c.settle_s, "0 … 3600 s");
  if (!within(c.sample_rate_hz, 1.0, 1e9))
    return bad("sample_rate_hz", c.sample_rate_hz, "1 … 1e9 Hz");

  PointMove m;
  m.cfg_ = c;
  m.dir_ = {std::cos(c.approach_rad), std::sin(c.approach_rad)};
  m.approach_start_ = {c.to.x - c.approach_nm * m.dir_.x, c.to.y - c.approach_nm * m.dir_.y};
  m.first_leg_nm_ = std::hypot(m.approach_start_.x - c.from.x, m.approach_start_.y - c.from.y);
  m.length_nm_ = m.first_leg_nm_ + c.approach_nm;
  const double n = std::ceil(m.length_nm_ * c.sample_rate_hz / c.speed_nm_s);
  const double settle = std::round(c.settle_s * c.sample_rate_hz);
  if (!(n + settle <= kMaxSamples)) {
    return bad("speed_nm_s", c.speed_nm_s, "a speed giving at most 9e15 samples",
               "the move of " + check::num(m.length_nm_) + " nm and settle_s would take " +
                   check::num(n + settle) + " samples");
  }
  m.path_samples_ = static_cast<std::uint64_t>(n);
  m.total_samples_ = m.path_samples_ + static_cast<std::uint64_t>(settle);
  m.step_nm_ = m.path_samples_ > 0 ? m.length_nm_ / n : 0.0;
  return m;
}

std::size_t PointMove::fill(std::uint64_t* index, std::span<double> x_nm,
                            std::span<double> y_nm) const {
  const std::size_t n = std::min(x_nm.size(), y_nm.size());
  const AxisNm& from = cfg_.from;
  const AxisNm& to = cfg_.to;
  for (std::size_t i = 0; i < n; ++i, ++*index) {
    if (*index >= path_samples_) {
      x_nm[i] = to.x;
      y_nm[i] = to.y;
      continue;
    }
    const double s = step_nm_ * static_cast<double>(*index);
    if (s < first_leg_nm_) {
      const double f = s / first_leg_nm_;
      x_nm[i] = from.x + (approach_start_.x - from.x) * f;
      y_nm[i] = from.y + (approach_start_.y - from.y) * f;
    } else {
      const double left = length_nm_ - s;  // still to go, along the approach direction
      x_nm[i] = to.x - dir_.x * left;
      y_nm[i] = to.y - dir_.y * left;
    }
  }
  return n;
}

std::uint64_t PointMove::path_samples() const {
  return path_samples_;
}

std::uint64_t PointMove::total_samples() const {
  return total_samples_;
}

AxisBox PointMove::box() const {
  AxisBox b{cfg_.to.x, cfg_.to.x, cfg_.to.y, cfg_.to.y};
  for (const AxisNm& p : {cfg_.from, approach_start_}) {
    b.x_min = std::min(b.x_min, p.x);
    b.x_max = std::max(b.x_max, p.x);
    b.y_min = std::min(b.y_min, p.y);
    b.y_max = std::max(b.y_max, p.y);
  }
  return b;
}

}  // namespace spmscan
