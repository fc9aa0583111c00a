// alloc_counter.hpp: how many times this thread called global operator new (alloc_counter.cpp).
#pragma once

#include <cstdint>

namespace spmscan::test {

/// Global operator new calls made by the calling thread so far.
std::uint64_t thread_allocations();

}  // namespace spmscan::test
