// triple_squeeze.cpp: the squeezed smooth loop, checked for overlap by its branch crossings.
#include "family/triple_squeeze.hpp"

#include "family/shifted_solved_loop.hpp"
#include "family/smooth.hpp"
#include "family/triple_crossings.hpp"
#include "model/param_check.hpp"

namespace spmscan {

Result<std::shared_ptr<const FamilyCurve>> make_triple_squeeze(const FamilySpec& spec) {
  LoopParams p;
  p.a = spec.get("a"), p.bx = spec.get("bx"), p.by = spec.get("by"), p.m = spec.get_int("m"),
  p.n = spec.get_int("n"), p.dalpha2_rad = spec.get("dalpha2_rad");
  auto inner = make_family(smooth_spec(p));
  if (!inner) return inner.error();
  // The overlap: the branches cross twice, cutting off an outer loop at each saturation point.
  const std::vector<double> cross = branch_crossings(*inner.value());
  if (cross.size() < 2) {
    return check::bad("dalpha2_rad", p.dalpha2_rad, "a Δα2 < 0 that makes the branches cross",
                      "no overlap for these a, bx, by, m, n (Leaf loops with m = 1 ignore Δα2)");
  }
  std::vector<DerivedValue> derived{
      {"overlap_y_low", cross.front(), "y where the branches cross below the centre loop"},
      {"overlap_y_high", cross.back(), "y where the branches cross above the centre loop"}};
  return SolvedLoop::of(*family_by_name("triple_squeeze"), spec, inner.value(), std::move(derived),
                        3);
}

}  // namespace spmscan
