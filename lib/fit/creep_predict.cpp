// creep_predict.cpp: a creep law's prediction of held steps, and the deconvolution of a record.
#include <algorithm>
#include <cmath>
#include <optional>

#include "fit/creep_fit.hpp"
#include "fit/creep_holds.hpp"
#include "model/param_check.hpp"

namespace spmscan {
namespace {

// The level the step into hold m starts from: L_{m−1} (levels[m]), or the measured one.
double start_level(const std::vector<double>& levels, const creep_detail::Prepared& p, int m) {
  return p.independent ? p.befores[m] : levels[m];
}

// Σ_{m≤j} ΔL_m·c(t − t_m) with ΔL_m = L_m − (its start level); levels[0] the level before hold 0.
// Independent holds: only m = j, from the hold's own starting level.
double creep_sum(const CreepModel* law, const std::vector<double>& levels,
                 const creep_detail::Prepared& p, int j, double t) {
  if (law == nullptr) return 0.0;
  double s = 0.0;
  for (int m = p.first(j); m <= j; ++m)
    s += (levels[m + 1] - start_level(levels, p, m)) * law->step_creep(t - p.step_t[m]);
  return s;
}

}  // namespace

Result<HoldPrediction> predict_holds(const CreepParams* params, std::span<const double> x,
                                     std::span<const double> y, double rate,
                                     std::span<const CreepHold> holds, const CreepFitOptions& o) {
  if (auto e = creep_detail::check_record(x, y, rate, holds, o)) return *e;
  std::optional<CreepModel> law;
  if (params != nullptr) {
    auto m = CreepModel::make(*params);
    if (!m) return m.error();
    law = m.value();
  }
  const CreepModel* c = law ? &*law : nullptr;
  const creep_detail::Prepared p = creep_detail::prepare(x, y, rate, holds, o);
  std::vector<double> levels{p.before};
  HoldPrediction r;
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  r.range = *hi - *lo;
  double sum = 0.0;
  for (std::size_t j = 0; j < holds.size(); ++j) {
    const int jj = static_cast<int>(j);
    const auto skip = static_cast<std::size_t>(std::ceil(o.settle_s * rate));
    const std::size_t b = std::min(holds[j].begin + skip, holds[j].end - 2);
    const auto win = static_cast<std::size_t>(std::ceil(o.level_window_s * rate));
    const std::size_t w = std::clamp(b + win, b + 1, holds[j].end - 1);
    // y − (creep of the earlier steps, with L_j unknown) = L_j·(1 + c(t − t_j)).
    double num = 0.0, den = 0.0;
    levels.push_back(levels.back());
    for (std::size_t i = b; i < w; ++i) {
      const double t = static_cast<double>(i) / rate;
      const double cj = c != nullptr ? c->step_creep(t - p.step_t[j]) : 0.0;
      const double prev = start_level(levels, p, jj);
      const double known = creep_sum(c, levels, p, jj, t) - (levels[j + 1] - prev) * cj;
      const double a = 1.0 + cj;
      num += a * (y[i] - known + prev * cj);
      den += a * a;
    }
    levels[j + 1] = num / den;
    for (std::size_t i = w; i < holds[j].end; ++i) {
      const double t = static_cast<double>(i) / rate;
      const double e = std::abs(y[i] - levels[j + 1] - creep_sum(c, levels, p, jj, t));
      sum += e;
      r.max_abs_error = std::max(r.max_abs_error, e);
      ++r.samples;
    }
  }
  r.mean_abs_error = r.samples > 0 ? sum / static_cast<double>(r.samples) : 0.0;
  const double range = r.range > 0.0 ? r.range : 1.0;
  r.mean_percent = 100.0 * r.mean_abs_error / range;
  r.max_percent = 100.0 * r.max_abs_error / range;
  return r;
}

Result<std::vector<double>> deconvolve_creep(const CreepParams& params, std::span<const double> y) {
  auto m = CreepModel::make(params);
  if (!m) return m.error();
  if (y.empty()) return check::bad("y", 0, "at least one sample");
  CreepModel c = m.value();
  c.reset(y[0]);
  std::vector<double> h(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i]))
      return check::bad("y[" + std::to_string(i) + "]", y[i], "finite numbers");
    h[i] = c.compensate(y[i]);
  }
  return h;
}

}  // namespace spmscan
