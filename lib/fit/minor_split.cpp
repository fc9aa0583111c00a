// minor_split.cpp: golden-section search of p on the HCE's replay of a measured record.
#include "fit/minor_split.hpp"

#include <cmath>

#include "hce/axis.hpp"
#include "model/param_check.hpp"

namespace spmscan {
namespace {

// RMS of the drive the HCE (with exponent p) gives for the measured y, against the measured x.
double replay_rms(const Loop& loop, double p, std::span<const double> x, std::span<const double> y,
                  double start_at) {
  HceAxis ax = HceAxis::make(loop, {.minor_split_exponent = p}).value();
  ax.reset(start_at);
  double s2 = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d = ax.drive(y[i]) - x[i];
    s2 += d * d;
  }
  return std::sqrt(s2 / static_cast<double>(x.size()));
}

}  // namespace

Result<MinorSplitFit> fit_minor_split_exponent(const LoopParams& params, std::span<const double> x,
                                               std::span<const double> y, double start_at) {
  if (x.size() != y.size()) {
    return check::bad("y", static_cast<double>(y.size()), "as many points as x");
  }
  if (x.size() < 100) return check::bad("x", static_cast<double>(x.size()), "at least 100 points");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) return check::bad("x", x[i], "finite numbers");
    if (!std::isfinite(y[i])) return check::bad("y", y[i], "finite numbers");
  }
  auto loop = Loop::make(params);
  if (!loop) return loop.error();
  if (auto axis = HceAxis::make(loop.value()); !axis) return axis.error();  // e.g. a Crescent
  auto f = [&](double p) { return replay_rms(loop.value(), p, x, y, start_at); };
  // Golden-section search: the RMS is smooth and, over this range, unimodal in p in practice.
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0.5, hi = 4.0;
  double c = hi - g * (hi - lo), d = lo + g * (hi - lo);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < 40 && hi - lo > 1e-4; ++it) {
    if (fc < fd) {
      hi = d;
      d = c;
      fd = fc;
      c = hi - g * (hi - lo);
      fc = f(c);
    } else {
      lo = c;
      c = d;
      fc = fd;
      d = lo + g * (hi - lo);
      fd = f(d);
    }
  }
  const double p = 0.5 * (lo + hi);
  return MinorSplitFit{p, f(p), f(1.0)};
}

}  // namespace spmscan
