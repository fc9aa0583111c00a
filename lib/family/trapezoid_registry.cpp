// trapezoid_registry.cpp: the registry entries of the trapezoid families.
#include <array>

#include "family/family.hpp"

namespace spmscan {

std::span<const FamilyInfo> trapezoid_families() {
  return {};
}

}  // namespace spmscan
