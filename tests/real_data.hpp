// real_data.hpp: the measured piezo loop beside the repository (../shared/data), for the tests.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace spmscan::testing_data {

/// <repo>/../shared/data/piezo-150V-1Hz.csv — kept outside the project (no licence to copy it).
inline std::filesystem::path real_loop_path() {
  return std::filesystem::path(__FILE__).parent_path() / "../../shared/data/piezo-150V-1Hz.csv";
}

/// True under CI (CI=true), where shared/ is always laid beside the clone.
inline bool in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::strcmp(ci, "true") == 0;
}

}  // namespace spmscan::testing_data

/// In a test body: without the measured loop the test fails under CI and is skipped elsewhere
/// (a clone without ../shared), saying so plainly — never counted as passed.
#define SPMSCAN_REQUIRE_REAL_DATA()                                                           \
  do {                                                                                        \
    const auto spmscan_real_ = ::spmscan::testing_data::real_loop_path();                     \
    if (!std::filesystem::exists(spmscan_real_)) {                                            \
      if (::spmscan::testing_data::in_ci()) {                                                 \
        FAIL() << "the measured loop " << spmscan_real_ << " is missing under CI";            \
      }                                                                                       \
      GTEST_SKIP() << "SKIPPED, not passed: the measured loop " << spmscan_real_              \
                   << " is not beside this clone (../shared/data); the real-data checks did " \
                      "not run";                                                              \
    }                                                                                         \
  } while (0)
