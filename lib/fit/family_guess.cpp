// family_guess.cpp: turning values, y = 0 crossings, noise and the slope grid of the family fit.
#include "fit/family_guess.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace spmscan::fit_detail {
namespace {

// The split as a fraction of bx when a branch never crosses y = 0, and the bounds of the guess.
constexpr double kFallbackSplit = 0.3, kMinSplit = 0.01, kMaxSplit = 0.95;
// Slope grids: tan γ per by/bx, tan β per by/(bx − a).
constexpr std::array kGammaGrid{-0.8, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75, 0.9};
constexpr std::array kBetaGrid{1.02, 1.1, 1.25, 1.5, 2.0, 3.0, 5.0, 10.0};

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

double degrees(double slope) {
  return std::atan(slope) * 180.0 / std::numbers::pi;
}

// Mean and standard error of the mean.
void mean_se(const std::vector<double>& v, double& mean, double& se) {
  double s = 0, s2 = 0;
  for (double q : v)
    s += q;
  mean = s / static_cast<double>(v.size());
  for (double q : v)
    s2 += (q - mean) * (q - mean);
  se = v.size() > 1 ? std::sqrt(s2 / static_cast<double>(v.size() - 1) / v.size()) : 0.0;
}

// The value of x at a turn within [from, to] (kind +1 a maximum): the drive turns at a corner,
// so the lines fitted to the samples on either side of the raw extreme i (excluding i, which
// may lie on either side) meet there — exact for a sampled triangle, where the raw extreme
// falls short by up to half a step and a parabola cuts the corner. Assumes even sampling near
// the turn; the raw extreme where the lines do not meet within a sample of i.
double corner_value(std::span<const double> x, std::size_t from, std::size_t to, int kind) {
  std::size_t i = from;
  for (std::size_t j = from; j <= to; ++j)
    if (kind > 0 ? x[j] > x[i] : x[j] < x[i]) i = j;
  const double raw = x[i];
  if (i < from + 2 || to < i + 2) return raw;
  // Least-squares line x = c + s·u over u = j − i for j in [lo, hi].
  const auto line = [&](std::size_t lo, std::size_t hi, double& c, double& slope) {
    double su = 0, sx = 0, suu = 0, sux = 0;
    const double count = static_cast<double>(hi - lo + 1);
    for (std::size_t j = lo; j <= hi; ++j) {
      const double u = static_cast<double>(j) - static_cast<double>(i);
      su += u;
      sx += x[j];
      suu += u * u;
      sux += u * x[j];
    }
    slope = (count * sux - su * sx) / (count * suu - su * su);
    c = (sx - slope * su) / count;
  };
  double c1, s1, c2, s2;
  line(from, i - 1, c1, s1);
  line(i + 1, to, c2, s2);
  if (!(kind * (s1 - s2) > 0.0)) return raw;
  const double u = (c2 - c1) / (s1 - s2);
  if (!(std::abs(u) <= 1.0)) return raw;
  return c1 + s1 * u;
}

}  // namespace

Result<FamilyData> read_family_data(std::span<const double> x, std::span<const double> y,
                                    const Directions& xd) {
  const std::size_t n = x.size();
  const std::size_t half = std::max<std::size_t>(xd.window / 2, 3);
  std::array<std::vector<double>, 2> x_turn, y_turn;  // [0] maxima, [1] minima
  for (std::size_t k = 0; k < xd.turns.size(); ++k) {
    const std::size_t i = xd.turns[k];
    const std::size_t from = i >= half ? i - half : 0, to = std::min(n - 1, i + half);
    const int kind = xd.kinds[k];
    double ysum = 0;
    for (std::size_t j = from; j <= to; ++j)
      ysum += y[j];
    x_turn[kind > 0 ? 0 : 1].push_back(corner_value(x, from, to, kind));
    y_turn[kind > 0 ? 0 : 1].push_back(ysum / static_cast<double>(to - from + 1));
  }
  if (x_turn[0].empty() || x_turn[1].empty()) {
    return ParamError{"x",
                      std::to_string(x_turn[0].size()) + " maxima, " +
                          std::to_string(x_turn[1].size()) + " minima",
                      "a drive that turns at its maximum and its minimum at least once each",
                      "bx is read off the turning values of x"};
  }
  FamilyData d;
  double top, bottom, se_top, se_bottom;
  mean_se(x_turn[0], top, se_top);
  mean_se(x_turn[1], bottom, se_bottom);
  d.bx = 0.5 * (top - bottom);
  d.bx_se = 0.5 * std::hypot(se_top, se_bottom);
  double y_top, y_bottom, unused;
  mean_se(y_turn[0], y_top, unused);
  mean_se(y_turn[1], y_bottom, unused);
  d.by = std::max(0.5 * (y_top - y_bottom), std::numeric_limits<double>::min());

  // Split points: where the smoothed y of each branch of x crosses 0, interpolated in x.
  const std::vector<double> ys = moving_average(y, xd.window);
  std::vector<double> up, down;
  for (std::size_t i = 1; i < n; ++i) {
    if (xd.dir[i] != xd.dir[i - 1]) continue;
    const double f0 = ys[i - 1], f1 = ys[i];
    if ((f0 < 0.0) == (f1 < 0.0) || f0 == f1) continue;
    (xd.dir[i] > 0 ? up : down).push_back(x[i - 1] + (x[i] - x[i - 1]) * (f0 / (f0 - f1)));
  }
  const double a =
      !up.empty() && !down.empty() ? 0.5 * (median(up) - median(down)) : kFallbackSplit * d.bx;
  d.a = std::clamp(a, kMinSplit * d.bx, kMaxSplit * d.bx);

  // Noise: the second differences of a straight part are noise alone; their median is robust
  // to the few at the corners. Var(y[i+1] − 2y[i] + y[i−1]) = 6σ².
  std::vector<double> d2;
  for (std::size_t i = 1; i + 1 < n; ++i)
    d2.push_back(std::abs(y[i + 1] - 2.0 * y[i] + y[i - 1]));
  d.noise_y = d2.empty() ? 0.0 : 1.4826 * median(d2) / std::sqrt(6.0);
  return d;
}

Result<Eigen::VectorXd> family_start(const FamilyResiduals& res, const FamilySpec& base,
                                     const FamilyData& data) {
  const auto& keys = res.keys();
  Eigen::VectorXd v(static_cast<Eigen::Index>(keys.size()));
  int beta = -1, gamma = -1;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    v[i] = base.get(keys[k]);
    if (keys[k] == "a") v[i] = data.a;
    if (keys[k] == "bx") v[i] = data.bx;
    if (keys[k] == "by") v[i] = data.by;
    if (keys[k] == "beta_deg") beta = static_cast<int>(k);
    if (keys[k] == "gamma_deg") gamma = static_cast<int>(k);
  }
  const std::span<const double> g_grid =
      gamma >= 0 ? std::span<const double>(kGammaGrid) : std::span<const double>();
  const std::span<const double> b_grid =
      beta >= 0 ? std::span<const double>(kBetaGrid) : std::span<const double>();
  const std::array<double, 1> none{std::nan("")};
  Eigen::VectorXd r(static_cast<Eigen::Index>(res.size()));
  Eigen::VectorXd best = v;
  double best_rss = std::numeric_limits<double>::infinity();
  for (double g : g_grid.empty() ? std::span<const double>(none) : g_grid) {
    for (double h : b_grid.empty() ? std::span<const double>(none) : b_grid) {
      Eigen::VectorXd t = v;
      if (gamma >= 0) t[gamma] = degrees(g * data.by / data.bx);
      if (beta >= 0) t[beta] = degrees(h * data.by / (data.bx - data.a));
      if (!res.eval(t, r)) continue;
      const double rss = r.head(static_cast<Eigen::Index>(res.points())).squaredNorm();
      if (rss < best_rss) {
        best_rss = rss;
        best = t;
      }
    }
  }
  if (!std::isfinite(best_rss)) {
    return ParamError{"family", "\"" + base.family + "\"",
                      "a family with a valid loop near the data's extent", "no start found"};
  }
  return best;
}

}  // namespace spmscan::fit_detail
