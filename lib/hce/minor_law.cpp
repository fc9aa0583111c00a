// minor_law.cpp: the branch map of each minor-loop law and the checks of its options.
#include "hce/minor_law.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "model/param_check.hpp"

namespace spmscan {

double MinorSplitTable::min_ratio(double r) {
  return std::pow(r, kMaxSplitExponent);
}
double MinorSplitTable::max_ratio(double r) {
  return std::pow(r, kMinSplitExponent);
}

double MinorSplitTable::at(double r) const {
  const int n = knots;
  if (r <= amplitude[0]) return ratio[0] * r / amplitude[0];  // the 1995 scaling below
  for (int k = 1; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (r <= amplitude[i]) {
      const double t = (r - amplitude[i - 1]) / (amplitude[i] - amplitude[i - 1]);
      return ratio[i - 1] + t * (ratio[i] - ratio[i - 1]);
    }
  }
  const auto l = static_cast<std::size_t>(n - 1);
  if (amplitude[l] >= 1.0) return ratio[l];
  const double t = (std::min(r, 1.0) - amplitude[l]) / (1.0 - amplitude[l]);
  return ratio[l] + t * (1.0 - ratio[l]);  // towards the limit cycle (1, 1)
}

Result<bool> check_table(const MinorSplitTable& t, const std::string& path, bool json_pointer) {
  auto name = [&](const char* member, int k) {
    const std::string i = std::to_string(k);
    return json_pointer ? path + "/" + member + "/" + i : path + "." + member + "[" + i + "]";
  };
  if (t.knots < 1 || t.knots > MinorSplitTable::kMaxKnots) {
    return check::bad(json_pointer ? path + "/amplitude" : path + ".knots", t.knots,
                      "1 … 8 knots");
  }
  for (int k = 0; k < t.knots; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double lo_r = k == 0 ? MinorSplitTable::kMinAmplitude : t.amplitude[i - 1];
    if (!(t.amplitude[i] >= lo_r && t.amplitude[i] <= 1.0 &&
          (k == 0 || t.amplitude[i] > t.amplitude[i - 1]))) {
      return check::bad(name("amplitude", k), t.amplitude[i],
                        "increasing, within 0.001 … 1 (bx*/bx)");
    }
    const double lo = std::max(MinorSplitTable::min_ratio(t.amplitude[i]),
                               k == 0 ? 0.0 : t.ratio[i - 1]);
    const double hi = MinorSplitTable::max_ratio(t.amplitude[i]);
    if (!(t.ratio[i] >= lo && t.ratio[i] <= hi)) {
      return check::bad(name("ratio", k), t.ratio[i],
                        "non-decreasing, within r^4 … r^0.5 of its amplitude r (here " +
                            std::to_string(lo) + " … " + std::to_string(hi) + ")");
    }
  }
  return true;
}

Result<bool> check_options(const HceOptions& options) {
  if (!(options.minor_split_exponent >= kMinSplitExponent &&
        options.minor_split_exponent <= kMaxSplitExponent)) {
    return check::bad("minor_split_exponent", options.minor_split_exponent,
                      "0.5 … 4 (1: the 1995 rule)");
  }
  switch (options.minor_loops) {
    case MinorLoopLaw::kScaled:
    case MinorLoopLaw::kCongruent:
      return true;
    case MinorLoopLaw::kTable:
      return check_table(options.split_table);
  }
  return check::bad("minor_loops", static_cast<double>(options.minor_loops),
                    "0 (scaled, 1995), 1 (congruent, Masing) or 2 (table)");
}

namespace detail {

HceBranchMap minor_branch_map(const MemoryBranch& b, const HceOptions& options,
                              const LimitCycleEnds& ends) {
  const double d = b.dir;
  const double span_y = b.to.y - b.from.y;
  HceBranchMap m;
  m.dir = d;
  // The major branch of direction d runs from X(−d) to X(d) while s goes from −d to d.
  const double x_from_unit = d > 0.0 ? ends.x_unit_lo : ends.x_unit_hi;
  const double x_to_unit = d > 0.0 ? ends.x_unit_hi : ends.x_unit_lo;
  if (!b.major && options.minor_loops == MinorLoopLaw::kCongruent) {
    // The major branch of direction d, shifted so that its start (the saturation point where the
    // opposite branch ends) lies on the turning point: s runs at the major loop's rate.
    m.s_gain = 1.0 / ends.by;
    m.s_off = -d - b.from.y * m.s_gain;
    m.kx = 1.0;
  } else if (std::abs(span_y) > 1e-15 * ends.by) {
    m.s_gain = 2.0 * d / span_y;
    m.s_off = -d - b.from.y * m.s_gain;
    m.kx = (b.to.x - b.from.x) / (x_to_unit - x_from_unit);
  } else {  // a branch of zero span: stay at its point
    m.s_gain = 0.0;
    m.s_off = -d;
    m.kx = 0.0;
  }
  m.x_off = b.from.x - m.kx * x_from_unit;
  // Minor loops thinner than the scaled limit cycle: a* = a·kx^p, i.e. the split weighted by
  // kx^(p − 1) on top of the scaling (exactly 1 for the limit cycle and for p = 1); the table
  // law weights a closed minor loop's split by q(kx)/kx, q = a*/a read at the loop's relative
  // amplitude r = kx, and a first-order reversal curve (towards the saturation point) by
  // kx^(p − 1) as the scaled law does: the two thin differently (a near-full closed loop keeps
  // the limit cycle's split, the reversal curve of a window does not).
  const double kx_abs = std::min(1.0, std::abs(m.kx));
  if (b.major || options.minor_loops == MinorLoopLaw::kCongruent) {
    m.w = 1.0;
  } else if (options.minor_loops == MinorLoopLaw::kTable && !b.to_saturation) {
    const MinorSplitTable& t = options.split_table;
    m.w = kx_abs > 0.0 ? t.at(kx_abs) / kx_abs : t.ratio[0] / t.amplitude[0];
  } else {
    m.w = std::pow(kx_abs, options.minor_split_exponent - 1.0);
  }
  return m;
}

}  // namespace detail
}  // namespace spmscan
