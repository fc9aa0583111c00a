// test_axis_storage.cpp: where an HceAxis keeps its branch table — not inline in every axis (1.5
// KiB, not 22), and the RT copy (copy_rt) into preallocated storage drives bit for bit as the
// original.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "family/smooth.hpp"
#include "hce/axis.hpp"

namespace spmscan {
namespace {

// Targets that reverse at several amplitudes (minor loops), within 95 % of the range.
std::vector<double> targets(const HceAxis& a) {
  std::vector<double> y;
  const double mid = 0.5 * (a.y_min() + a.y_max()), half = 0.5 * (a.y_max() - a.y_min());
  for (int i = 0; i < 4000; ++i)
    y.push_back(mid + 0.95 * half * std::sin(0.01 * i) * std::cos(0.0013 * i));
  return y;
}

TEST(HceAxisStorage, AClosedFormAxisDoesNotCarryABranchTable) {
  // 22 KiB with the two 256-cell tables inline; without them the turning-point stack dominates.
  EXPECT_LE(sizeof(HceAxis), 2048u);
}

TEST(HceAxisStorage, TheRtCopyOfATabulatedAxisDrivesBitForBitFromItsOwnStorage) {
  const FamilyInfo* info = family_by_name("backlash_gain");
  ASSERT_NE(info, nullptr);
  auto curve = make_family(default_family_spec(*info));
  ASSERT_TRUE(curve.ok()) << curve.error().message();
  auto made = HceAxis::make(*curve.value());
  ASSERT_TRUE(made.ok()) << made.error().message();
  ASSERT_TRUE(made->inverse().tabulated());

  BranchTable storage;
  HceAxis rt = HceAxis::make(Loop::make({}).value()).value();  // some axis, overwritten
  rt.copy_rt(made.value(), &storage);
  EXPECT_EQ(&rt.inverse().table(), &storage);
  EXPECT_EQ(storage.y_max(), made->inverse().table().y_max());

  HceAxis original = made.value();
  made = ParamError{};  // the original's table outlives this; the RT copy needs only storage
  const std::vector<double> y = targets(original);
  std::vector<double> xa(y.size()), xb(y.size());
  original.drive_block(y, xa);
  rt.drive_block(y, xb);
  for (std::size_t i = 0; i < y.size(); ++i)
    ASSERT_EQ(xa[i], xb[i]) << i;
}

TEST(HceAxisStorage, TheRtCopyOfAClosedFormAxisNeedsNoStorage) {
  const HceAxis src = HceAxis::make(Loop::make({.a = 30, .bx = 300, .by = 900}).value()).value();
  HceAxis rt = HceAxis::make(Loop::make({}).value()).value();
  rt.copy_rt(src, nullptr);
  const std::vector<double> y = targets(src);
  std::vector<double> xa(y.size()), xb(y.size());
  HceAxis a = src;
  a.drive_block(y, xa);
  rt.drive_block(y, xb);
  for (std::size_t i = 0; i < y.size(); ++i)
    ASSERT_EQ(xa[i], xb[i]) << i;
}

}  // namespace
}  // namespace spmscan
