// calib_correction.cpp: the upper quantile of |forward-model error| per unit of open minor-loop
// span.
#include "calib/calib_correction.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "hce/axis.hpp"
#include "hce/correction.hpp"
#include "hce/forward.hpp"

namespace spmscan {
namespace {

// Samples whose open span is below this fraction of the loop's range 2·by are not fitted: their
// ratio is noise over nothing.
constexpr double kMinSpanFraction = 0.05;

}  // namespace

Result<OpenSpanFit> fit_error_per_open_span(const LoopParams& params, const HceOptions& options,
                                            std::span<const MinorRecord> records) {
  // Validates the records, the loop and the options (errors named as fit_minor_law names them).
  if (auto check = minor_law_error(params, options, records); !check) return check.error();
  const Loop loop = Loop::make(params).value();
  const HceForward model = HceForward::make(loop, options).value();
  const HceAxis hce = HceAxis::make(loop, options).value();
  const CorrectionParams unit{.error_per_open_span = 1.0};  // the open span itself
  const double min_span = kMinSpanFraction * 2.0 * params.by;
  std::vector<double> ratio;
  double sum = 0.0;
  for (const MinorRecord& rec : records) {
    if (rec.near_full) continue;
    HceForward f = model;
    HceAxis a = hce;
    f.reset(rec.start_at);
    a.reset(rec.start_at);
    for (std::size_t i = 0; i < rec.x.size(); ++i) {
      const double yhat = f.step(rec.x[i]);
      a.drive(yhat);  // the memory an HCE aiming at ŷ holds: the engine's estimate's input
      const double span = correction_error_estimate(a, unit);
      if (i < rec.warmup || span < min_span) continue;
      const double e = std::abs(yhat - rec.y[i]);
      ratio.push_back(e / span);
      sum += e;
    }
  }
  OpenSpanFit r;
  r.samples = ratio.size();
  if (ratio.empty()) return r;
  r.mean_error_nm = sum / static_cast<double>(ratio.size());
  const auto q =
      ratio.begin() + static_cast<std::ptrdiff_t>(kOpenSpanQuantile * (ratio.size() - 1));
  std::nth_element(ratio.begin(), q, ratio.end());
  r.error_per_open_span = std::min(*q, CorrectionParams::kMaxErrorPerOpenSpan);
  return r;
}

}  // namespace spmscan
