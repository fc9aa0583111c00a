// guess.cpp: the initial parameters of the fit from the turning points and crossings of the data.
#include "fit/guess.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "model/param_check.hpp"

namespace spmscan::fit_detail {
namespace {

// The value at a turn with its standard error, and the noise of the samples around it.
struct TurnValue {
  double value = 0, se = 0, sigma = 0;
  bool fitted = false;  // false: too few samples for a parabola (se = sigma = 0)
};

// The value of v at a turn: the vertex of the least-squares parabola through the raw samples
// of the smoothing window around it (unbiased for a smooth extremum, unlike the moving average,
// and averaging the noise, unlike the raw extreme); the smoothed value where no parabola bends
// the right way (a flat or noisy turn), with the noise of the samples as its standard error.
// Otherwise the standard error is that of the fitted value at the vertex (the vertex's own
// position does not matter to first order there).
TurnValue turn_value(std::span<const double> raw, const Directions& d, std::size_t k) {
  const std::size_t i = d.turns[k];
  const std::size_t half = std::max<std::size_t>(d.window / 2, 3);
  const std::size_t from = i >= half ? i - half : 0, to = std::min(raw.size() - 1, i + half);
  TurnValue tv;
  tv.value = d.smoothed[i];
  if (to - from < 5) return tv;
  const auto rows = static_cast<Eigen::Index>(to - from + 1);
  Eigen::MatrixXd A(rows, 3);
  Eigen::VectorXd b(rows);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const double u =
        static_cast<double>(from + static_cast<std::size_t>(r)) - static_cast<double>(i);
    A(r, 0) = 1.0;
    A(r, 1) = u;
    A(r, 2) = u * u;
    b[r] = raw[from + static_cast<std::size_t>(r)];
  }
  const Eigen::Matrix3d normal = A.transpose() * A;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
  if (ldlt.info() != Eigen::Success) return tv;
  const Eigen::Vector3d c = ldlt.solve(A.transpose() * b);
  tv.sigma = std::sqrt((A * c - b).squaredNorm() / static_cast<double>(rows - 3));
  tv.fitted = true;
  if (!(d.kinds[k] * c[2] < 0.0)) {  // no maximum (minimum) of the parabola
    tv.se = tv.sigma;
    return tv;
  }
  const double lo = static_cast<double>(from) - static_cast<double>(i);
  const double hi = static_cast<double>(to) - static_cast<double>(i);
  const double u = std::clamp(-c[1] / (2.0 * c[2]), lo, hi);
  const Eigen::Vector3d g(1.0, u, u * u);
  tv.value = g.dot(c);
  tv.se = tv.sigma * std::sqrt(g.dot(ldlt.solve(g)));
  return tv;
}

// Turning values of v of the given kind: their mean, or their extreme (largest maximum, least
// minimum) when `extreme`, with its standard error; the extreme of the smoothed v when there is
// no turn of that kind. noise2/noise_count accumulate the squared noise of the turns.
double turning_level(std::span<const double> raw, const Directions& d, int kind, bool extreme,
                     double& se, double& noise2, int& noise_count) {
  std::span<const double> v = d.smoothed;
  double sum = 0.0, sum_se2 = 0.0, best = kind > 0 ? -INFINITY : INFINITY, best_se = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < d.turns.size(); ++k) {
    if (d.kinds[k] != kind) continue;
    const TurnValue t = turn_value(raw, d, k);
    sum += t.value;
    sum_se2 += t.se * t.se;
    if (kind > 0 ? t.value > best : t.value < best) {
      best = t.value;
      best_se = t.se;
    }
    if (t.fitted) {
      noise2 += t.sigma * t.sigma;
      ++noise_count;
    }
    ++count;
  }
  if (count > 0) {
    se = extreme ? best_se : std::sqrt(sum_se2) / count;
    return extreme ? best : sum / count;
  }
  se = 0.0;
  return kind > 0 ? *std::max_element(v.begin(), v.end()) : *std::min_element(v.begin(), v.end());
}

// Mean of x at the turns of y of the given kind (NaN when there is none).
double x_at_turns(std::span<const double> x, const Directions& yd, int kind) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < yd.turns.size(); ++k) {
    if (yd.kinds[k] != kind) continue;
    sum += x[yd.turns[k]];
    ++count;
  }
  return count > 0 ? sum / count : NAN;
}

double median(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  return 0.5 * (*mid + *std::max_element(v.begin(), mid));
}

// Below this fraction of bx the split is taken as noise around an unsplit loop.
constexpr double kMinSplit = 0.01;

}  // namespace

Extent data_extent(std::span<const double> x, std::span<const double> y, const Directions& xd,
                   const Directions& yd) {
  Extent e;
  double nx2 = 0.0, ny2 = 0.0;
  int nx = 0, ny = 0;
  e.x_top = turning_level(x, xd, +1, true, e.se_x_top, nx2, nx);
  e.x_bottom = turning_level(x, xd, -1, true, e.se_x_bottom, nx2, nx);
  e.y_top = turning_level(y, yd, +1, false, e.se_y_top, ny2, ny);
  e.y_bottom = turning_level(y, yd, -1, false, e.se_y_bottom, ny2, ny);
  e.noise_y = ny > 0 ? std::sqrt(ny2 / ny) : 0.0;
  return e;
}

Result<Theta> initial_guess(std::span<const double> x, std::span<const double> y,
                            const Directions& xd, const Directions& yd, int n) {
  const Extent e = data_extent(x, y, xd, yd);
  Theta p{};
  p[kBy] = 0.5 * (e.y_top - e.y_bottom);
  p[kY0] = 0.5 * (e.y_top + e.y_bottom);
  p[kBx] = 0.5 * (e.x_top - e.x_bottom);
  p[kX0] = 0.5 * (e.x_top + e.x_bottom);

  // Split points: where the smoothed y of each branch crosses y0, interpolated in x.
  const std::span<const double> ys = yd.smoothed;
  std::vector<double> up, down;
  for (std::size_t i = 1; i < ys.size(); ++i) {
    if (yd.dir[i] != yd.dir[i - 1]) continue;
    const double f0 = ys[i - 1] - p[kY0], f1 = ys[i] - p[kY0];
    if ((f0 < 0.0) == (f1 < 0.0) || f0 == f1) continue;
    const double xc = x[i - 1] + (x[i] - x[i - 1]) * (f0 / (f0 - f1));
    (yd.dir[i] > 0 ? up : down).push_back(xc);
  }
  double a = kMinSplit * p[kBx];
  if (!up.empty() && !down.empty()) {
    const double x_up = median(up), x_down = median(down);
    a = 0.5 * (x_up - x_down);
    if (a < -kMinSplit * p[kBx]) {
      return ParamError{"a", check::num(a), "a ≥ 0: a loop that runs counter-clockwise",
                        "the branch rising in y crosses y0 left of the falling one, so the loop "
                        "runs clockwise: negate x (or y) before fitting"};
    }
    a = std::max(a, kMinSplit * p[kBx]);
    if (n % 2 == 0) {  // Crescent: x0 between the split points, both saturation points at x0 + bx
      p[kX0] = 0.5 * (x_up + x_down);
      double sat = 0.0;
      int count = 0;
      for (int kind : {+1, -1}) {
        const double v = x_at_turns(xd.smoothed, yd, kind);
        if (std::isfinite(v)) {
          sat += v;
          ++count;
        }
      }
      if (count > 0) p[kBx] = std::max(sat / count - p[kX0], 2.0 * a);
    }
  }
  p[kA] = a;
  return p;
}

}  // namespace spmscan::fit_detail
