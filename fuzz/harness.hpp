// harness.hpp: what every fuzz target shares — reporting a broken expectation as a crash.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace spmscan::fuzz {

/// An expectation of the target broken (a reply that is not JSON, a round trip that fails): say
/// what and abort, so that libFuzzer records the input as a crash.
[[noreturn]] inline void harness_failure(const std::string& what) {
  std::fprintf(stderr, "fuzz harness: %s\n", what.c_str());
  std::abort();
}

}  // namespace spmscan::fuzz
