// shifted_solved_loop.cpp: construction of a SolvedLoop.
#include "family/shifted_solved_loop.hpp"

namespace spmscan {

std::shared_ptr<const FamilyCurve> SolvedLoop::of(const FamilyInfo& info, FamilySpec spec,
                                                  std::shared_ptr<const FamilyCurve> inner,
                                                  std::vector<DerivedValue> derived,
                                                  int sub_loops) {
  return std::shared_ptr<const FamilyCurve>(
      new SolvedLoop(info, std::move(spec), std::move(inner), std::move(derived), sub_loops));
}

}  // namespace spmscan
