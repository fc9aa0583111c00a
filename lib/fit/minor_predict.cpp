// minor_predict.cpp: forward replay after a warm-up, offset removed, errors in % of range.
#include "fit/minor_predict.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "hce/forward.hpp"
#include "model/param_check.hpp"

namespace spmscan {

Result<PredictionError> prediction_error(const LoopParams& params, const HceOptions& options,
                                         std::span<const double> warmup, std::span<const double> x,
                                         std::span<const double> y) {
  if (y.size() != x.size()) return check::bad("y", static_cast<double>(y.size()), "as many as x");
  if (x.size() < 2) return check::bad("x", static_cast<double>(x.size()), "at least 2 points");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) return check::bad("x", x[i], "finite numbers");
    if (!std::isfinite(y[i])) return check::bad("y", y[i], "finite numbers");
  }
  for (double w : warmup)
    if (!std::isfinite(w)) return check::bad("warmup", w, "finite numbers");
  auto loop = Loop::make(params);
  if (!loop) return loop.error();
  auto model = HceForward::make(loop.value(), options);
  if (!model) return model.error();
  HceForward& f = model.value();
  f.reset(-1.0);
  for (double w : warmup)
    f.step(w);
  std::vector<double> d(x.size());
  double mean = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    d[i] = f.step(x[i]) - y[i];
    mean += d[i];
  }
  mean /= static_cast<double>(x.size());
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  const double range = *hi - *lo;
  if (!(range > 0.0)) return check::bad("y", range, "a record whose displacement varies");
  PredictionError e;
  e.offset = mean;
  double s2 = 0.0;
  for (double di : d) {
    const double a = std::abs(di - mean);
    e.mean_percent += a;
    e.max_percent = std::max(e.max_percent, a);
    s2 += a * a;
  }
  e.mean_percent *= 100.0 / (static_cast<double>(d.size()) * range);
  e.max_percent *= 100.0 / range;
  e.rms = std::sqrt(s2 / static_cast<double>(d.size()));
  return e;
}

}  // namespace spmscan
