// spsc_ring_test.cpp: the SPSC ring — capacity, all-or-nothing bulk push, and a 2-thread stress.
#include "rt/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <thread>
#include <vector>

namespace spmscan::rt {
namespace {

TEST(SpscRing, HoldsExactlyItsCapacityEvenWhenNotAPowerOfTwo) {
  SpscRing<int> r(5);
  EXPECT_EQ(r.capacity(), 5u);
  for (int i = 0; i < 5; ++i)
    EXPECT_TRUE(r.try_push(i));
  EXPECT_FALSE(r.try_push(99));
  EXPECT_EQ(r.size(), 5u);
  EXPECT_EQ(r.free_space(), 0u);
  int v = -1;
  EXPECT_TRUE(r.try_pop(v));
  EXPECT_EQ(v, 0);
  EXPECT_TRUE(r.try_push(5));
  for (int i = 1; i <= 5; ++i) {
    ASSERT_TRUE(r.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(r.try_pop(v));
  EXPECT_EQ(v, 5);  // untouched when empty
  EXPECT_TRUE(r.empty());
}

TEST(SpscRing, BulkPushIsAllOrNothingAndPopTakesWhatThereIs) {
  SpscRing<std::uint32_t> r(8);
  const std::array<std::uint32_t, 6> a = {1, 2, 3, 4, 5, 6};
  EXPECT_TRUE(r.try_push_n(a));
  EXPECT_FALSE(r.try_push_n(std::span(a).first(3)));  // 6 + 3 > 8: nothing pushed
  EXPECT_EQ(r.size(), 6u);
  EXPECT_TRUE(r.try_push_n(std::span(a).first(2)));
  std::array<std::uint32_t, 16> out{};
  ASSERT_EQ(r.pop_n(out), 8u);
  const std::array<std::uint32_t, 8> want = {1, 2, 3, 4, 5, 6, 1, 2};
  EXPECT_TRUE(std::equal(want.begin(), want.end(), out.begin()));
  EXPECT_EQ(r.pop_n(out), 0u);
}

TEST(SpscRing, EmplaceDoesNotCallMakeWhenFull) {
  SpscRing<int> r(2);
  int calls = 0;
  EXPECT_TRUE(r.try_emplace_n(2, [&](std::size_t i) { return ++calls + static_cast<int>(i); }));
  EXPECT_FALSE(r.try_emplace_n(1, [&](std::size_t) { return ++calls; }));
  EXPECT_EQ(calls, 2);
}

// A producer pushes a counting sequence in random-sized bulks, a consumer pops in random-sized
// bulks: every value arrives once, in order, across many wrap-arounds of a small ring.
TEST(SpscRing, TwoThreadStressKeepsOrderAndLosesNothing) {
  constexpr std::uint64_t kTotal = 2'000'000;
  SpscRing<std::uint64_t> ring(1000);
  std::thread producer([&ring] {
    std::mt19937_64 rng(12345);
    std::uniform_int_distribution<std::size_t> len(1, 64);
    std::vector<std::uint64_t> chunk;
    std::uint64_t next = 0;
    while (next < kTotal) {
      chunk.resize(std::min<std::uint64_t>(len(rng), kTotal - next));
      for (auto& v : chunk)
        v = next++;
      if (chunk.size() == 1) {
        while (!ring.try_push(chunk[0]))
          std::this_thread::yield();
      } else {
        while (!ring.try_push_n(chunk))
          std::this_thread::yield();
      }
    }
  });
  std::mt19937_64 rng(678);
  std::uniform_int_distribution<std::size_t> len(1, 80);
  std::vector<std::uint64_t> out(80);
  std::uint64_t expected = 0, mismatches = 0;
  while (expected < kTotal) {
    const std::size_t n = ring.pop_n(std::span(out).first(len(rng)));
    if (n == 0) std::this_thread::yield();
    for (std::size_t i = 0; i < n; ++i)
      mismatches += out[i] != expected++;
  }
  producer.join();
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(expected, kTotal);
  EXPECT_TRUE(ring.empty());
}

}  // namespace
}  // namespace spmscan::rt
