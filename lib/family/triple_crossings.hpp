// triple_crossings.hpp: how often a loop's ascending and descending branches cross each other.
#pragma once

#include <vector>

#include "model/curve.hpp"

namespace spmscan {

/// The heights y where the ascending and descending branches of c cross, in increasing order,
/// for loops whose y is monotonic on each branch (each branch a graph x(y)): the sign changes of
/// x_asc(y) − x_desc(y) over the open y range. None for a single loop, one for a figure 8, two
/// for a triple loop with overlap.
std::vector<double> branch_crossings(const Curve& c);

}  // namespace spmscan
