// rt_alloc_test.cpp: write(), queued_samples() and true_position() allocate nothing on the
// calling (RT) thread, for every driver (global operator new counted in alloc_counter.cpp).
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "blocks.hpp"
#include "common/alloc_counter.hpp"
#include "drivers/driver.hpp"

namespace spmscan {
namespace {

using nlohmann::json;

void expect_no_allocation_in_write(const std::string& name, const json& options) {
  constexpr int kBlocks = 200;
  constexpr std::size_t kN = 100;
  auto d = make_driver(name);
  const auto info = d->configure(options, 1e6);
  ASSERT_TRUE(info.ok()) << name;
  ASSERT_EQ(d->activate(), DriverCode::kOk) << d->last_error();
  // All test data exists before counting; the loop itself only calls the driver.
  std::vector<std::unique_ptr<test::BlockData>> blocks;
  for (int k = 0; k < kBlocks; ++k)
    blocks.push_back(std::make_unique<test::BlockData>(k * kN, kN, 1e6));
  std::array<DriverCode, kBlocks> codes{};
  double x = 0, y = 0;
  std::uint64_t queued = 0;
  const std::uint64_t before = test::thread_allocations();
  for (int k = 0; k < kBlocks; ++k) {
    codes[k] = d->write(blocks[k]->block);
    queued += d->queued_samples();
    d->true_position(&x, &y);
  }
  const std::uint64_t after = test::thread_allocations();
  EXPECT_EQ(after - before, 0u) << name;
  for (DriverCode c : codes)
    EXPECT_TRUE(c == DriverCode::kOk || c == DriverCode::kUnderrun)
        << name << ": " << driver_code_text(c);
  EXPECT_LE(queued, std::uint64_t{kBlocks} * info->fifo_samples);  // never beyond the FIFO
  EXPECT_EQ(d->deactivate(), DriverCode::kOk) << d->last_error();
}

TEST(RtSafety, CounterSeesAnAllocation) {
  const std::uint64_t before = test::thread_allocations();
  auto p = std::make_unique<std::vector<int>>(10);
  EXPECT_GE(test::thread_allocations() - before, 2u);
}

TEST(RtSafety, NullWriteAllocatesNothing) {
  expect_no_allocation_in_write("null", json{{"fifo_samples", 1 << 20}});
}

TEST(RtSafety, FileWriteAllocatesNothing) {
  test::TempDir dir;
  for (const char* format : {"csv", "binary"})
    expect_no_allocation_in_write(
        "file", json{{"path", dir.file("rt.out")}, {"format", format}, {"fifo_samples", 1 << 16}});
}

TEST(RtSafety, SimWriteAllocatesNothing) {
  test::TempDir dir;
  expect_no_allocation_in_write("sim", json{{"fifo_samples", 1 << 16}});
  expect_no_allocation_in_write("sim", json{{"record_path", dir.file("rt.rec")},
                                            {"fifo_samples", 1 << 16},
                                            {"piezo", {{"creep", true}, {"drift", true}}}});
}

}  // namespace
}  // namespace spmscan
