// fifo_clock_test.cpp: the emulated DAC FIFO on a clock the test sets.
#include "drivers/fifo_clock.hpp"

#include <gtest/gtest.h>

namespace spmscan {
namespace {

std::int64_t fake_ns = 0;
std::int64_t fake_now() noexcept {
  return fake_ns;
}

constexpr std::int64_t kMs = 1'000'000;

TEST(FifoClock, DrainsAtTheSampleRateFromTheFirstBlock) {
  FifoClock f(&fake_now);
  f.configure(1000.0, 500);  // 1 sample per ms
  fake_ns = 7 * kMs;
  f.start();
  fake_ns = 50 * kMs;  // the gap before the first block is no underrun
  EXPECT_EQ(f.queued(), 0u);
  EXPECT_FALSE(f.commit(300, f.now()));
  EXPECT_EQ(f.queued(), 300u);
  fake_ns += 120 * kMs;
  EXPECT_EQ(f.queued(), 180u);
  EXPECT_TRUE(f.fits(320, f.now()));
  EXPECT_FALSE(f.fits(321, f.now()));
  EXPECT_FALSE(f.commit(100, f.now()));
  EXPECT_EQ(f.queued(), 280u);
  EXPECT_EQ(f.underrun_samples(), 0u);
}

TEST(FifoClock, ALateBlockCountsTheMissingSamplesAndRestartsTheFifo) {
  FifoClock f(&fake_now);
  f.configure(1000.0, 500);
  fake_ns = 0;
  f.start();
  EXPECT_FALSE(f.commit(100, f.now()));
  fake_ns = 100 * kMs;  // ran dry exactly now: not yet an underrun
  EXPECT_EQ(f.queued(), 0u);
  EXPECT_FALSE(f.commit(10, f.now()));
  fake_ns = 150 * kMs;  // 40 samples were due that nobody wrote
  EXPECT_EQ(f.queued(), 0u);
  EXPECT_TRUE(f.commit(20, f.now()));
  EXPECT_EQ(f.underrun_samples(), 40u);
  EXPECT_EQ(f.queued(), 20u);
  EXPECT_EQ(f.written(), 170u);
  f.start();
  EXPECT_EQ(f.underrun_samples(), 0u);
  EXPECT_EQ(f.queued(), 0u);
}

}  // namespace
}  // namespace spmscan
