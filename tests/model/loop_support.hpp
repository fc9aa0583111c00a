// loop_support.hpp: helpers shared by the model tests.
#pragma once

#include <gtest/gtest.h>

#include "model/loop.hpp"

namespace spmscan::testing_model {

/// The loop of p, failing the test (with the validation message) when p is invalid.
inline Loop make(const LoopParams& p) {
  auto l = Loop::make(p);
  EXPECT_TRUE(l.ok()) << (l.ok() ? "" : l.error().message());
  return l.value();
}

}  // namespace spmscan::testing_model
