// alloc_counter.hpp: counts of global operator new/delete calls, for the tests' RT checks.
#pragma once

#include <cstdint>

namespace spmscan::test {

/// Global operator new calls (every form, aligned too) made by the calling thread so far.
std::uint64_t thread_allocations();
/// Global operator new calls made by every thread of the test binary so far.
std::uint64_t total_allocations();
/// Marks the calling thread as watched (on = true) or not: every operator new and every
/// delete of a non-null pointer it makes from now on is added to watched_calls().
void watch_this_thread(bool on = true);
/// New and delete calls made by watched threads since the last reset_watched().
std::uint64_t watched_calls();
/// Zeroes watched_calls().
void reset_watched();

}  // namespace spmscan::test
