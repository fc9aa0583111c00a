// compound_registry.cpp: the registry entries of the compound families.
#include <array>

#include "family/family.hpp"

namespace spmscan {

std::span<const FamilyInfo> compound_families() {
  return {};
}

}  // namespace spmscan
