// composite.cpp: validation and output scale of a weighted sum of powers of loops (2020:27).
#include "model/composite.hpp"

#include "model/param_check.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace spmscan {

CompositeLoop::CompositeLoop(std::vector<CompositeTerm> terms, std::vector<Loop> loops)
    : terms_(std::move(terms)), loops_(std::move(loops)) {
  constexpr int kSamples = 2048;
  double m = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    m = std::max(m, std::abs(eval(2.0 * std::numbers::pi * i / kSamples).y));
  }
  y_scale_ = m > 0.0 ? m : 1.0;
}

Result<CompositeLoop> CompositeLoop::make(const std::vector<CompositeTerm>& terms) {
  if (terms.empty()) return ParamError{"terms", "[]", "a list of 1 … 16 terms", {}};
  if (terms.size() > kMaxTerms) {
    return ParamError{"terms", std::to_string(terms.size()) + " terms", "1 … 16 terms", {}};
  }
  std::vector<Loop> loops;
  loops.reserve(terms.size());
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const std::string at = "terms[" + std::to_string(i) + "].";
    const CompositeTerm& t = terms[i];
    auto loop = Loop::make(t.loop);
    if (!loop) {
      ParamError e = loop.error();
      e.field = at + e.field;
      return e;
    }
    if (!std::isfinite(t.x_weight)) {
      return ParamError{at + "x_weight", check::num(t.x_weight), "a finite number", {}};
    }
    if (!std::isfinite(t.y_weight)) {
      return ParamError{at + "y_weight", check::num(t.y_weight), "a finite number", {}};
    }
    if (t.x_power < 1 || t.x_power > kMaxPower) {
      return ParamError{at + "x_power", std::to_string(t.x_power), "an integer 1 … 99", {}};
    }
    if (t.y_power < 1 || t.y_power > kMaxPower) {
      return ParamError{at + "y_power", std::to_string(t.y_power), "an integer 1 … 99", {}};
    }
    loops.push_back(loop.value());
  }
  return CompositeLoop(terms, std::move(loops));
}

}  // namespace spmscan
