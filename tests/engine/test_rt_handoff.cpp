// test_rt_handoff.cpp: the triple buffer and the seqlock — a reader never sees a torn or stale-
// after-fresh value, while the writer runs at full speed in another thread.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "rt/seqlock.hpp"
#include "rt/triple_buffer.hpp"

namespace spmscan::rt {
namespace {

// A value whose words must all agree: a torn copy shows.
struct Stamp {
  std::array<std::uint64_t, 16> w{};
  explicit Stamp(std::uint64_t v = 0) { w.fill(v); }
  bool whole() const {
    for (auto x : w)
      if (x != w[0]) return false;
    return true;
  }
};

TEST(TripleBuffer, ReaderSeesTheInitialThenOnlyNewerWholeValues) {
  TripleBuffer<Stamp> tb(Stamp(7));
  EXPECT_FALSE(tb.update());
  EXPECT_EQ(tb.read().w[0], 7u);
  tb.write(Stamp(8));
  tb.write(Stamp(9));
  EXPECT_TRUE(tb.update());
  EXPECT_EQ(tb.read().w[0], 9u);  // the latest, not the first unread
  EXPECT_FALSE(tb.update());
  EXPECT_EQ(tb.read().w[0], 9u);

  constexpr std::uint64_t kWrites = 200000;
  std::thread writer([&] {
    for (std::uint64_t i = 10; i < 10 + kWrites; ++i)
      tb.write(Stamp(i));
  });
  std::uint64_t last = 9, updates = 0;
  while (last < 9 + kWrites) {
    if (!tb.update()) continue;
    ++updates;
    const Stamp& s = tb.read();
    ASSERT_TRUE(s.whole());
    ASSERT_GT(s.w[0], last);  // never older than what it had
    last = s.w[0];
  }
  writer.join();
  EXPECT_GT(updates, 0u);
}

TEST(Seqlock, CopiesAreNeverTorn) {
  Seqlock<Stamp> sl;
  EXPECT_EQ(sl.load().w[0], 0u);
  sl.store(Stamp(3));
  EXPECT_EQ(sl.load().w[0], 3u);
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t i = 4; i < 300000; ++i)
      sl.store(Stamp(i));
    done = true;
  });
  std::uint64_t last = 0, reads = 0;
  while (!done) {
    const Stamp s = sl.load();
    ASSERT_TRUE(s.whole());
    ASSERT_GE(s.w[0], last);
    last = s.w[0];
    ++reads;
  }
  writer.join();
  EXPECT_EQ(sl.load().w[0], 299999u);
  EXPECT_GT(reads, 0u);
}

}  // namespace
}  // namespace spmscan::rt
