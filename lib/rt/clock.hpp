// clock.hpp: the monotonic clock in nanoseconds and timespec arithmetic — the one home of
// clock_gettime for the RT loop, its stage timing and the software drivers' FIFO clocks.
#pragma once

#include <time.h>

#include <cstdint>

namespace spmscan::rt {

inline constexpr std::int64_t kNsPerS = 1'000'000'000;

/// t in ns.
inline std::int64_t to_ns(const timespec& t) {
  return static_cast<std::int64_t>(t.tv_sec) * kNsPerS + t.tv_nsec;
}

/// The clock `id` in ns (CLOCK_MONOTONIC by default; the vDSO, no system call).
inline std::int64_t now_ns(clockid_t id = CLOCK_MONOTONIC) {
  timespec ts{};
  clock_gettime(id, &ts);
  return to_ns(ts);
}

/// Advances *t by ns ≥ 0, keeping tv_nsec below one second.
inline void add_ns(timespec* t, std::int64_t ns) {
  const std::int64_t total = t->tv_nsec + ns;
  t->tv_sec += total / kNsPerS;
  t->tv_nsec = total % kNsPerS;
}

}  // namespace spmscan::rt
