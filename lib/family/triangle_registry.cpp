// triangle_registry.cpp: the registry entries of the triangle families.
#include <array>

#include "family/family.hpp"

namespace spmscan {

std::span<const FamilyInfo> triangle_families() {
  return {};
}

}  // namespace spmscan
