// test_raster.cpp: the triangle raster — timing, pixels, overscan, slow axis, return, resuming.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "scan/raster.hpp"

namespace spmscan {
namespace {

struct Rendered {
  std::vector<double> u, v;
  std::vector<RasterTag> tag;
};

Rendered render(const Raster& r, RasterState& s, std::size_t n) {
  Rendered out{std::vector<double>(n), std::vector<double>(n), std::vector<RasterTag>(n)};
  EXPECT_EQ(r.fill(s, out.u, out.v, out.tag), n);
  return out;
}

bool has(const RasterTag& t, std::uint16_t flag) {
  return (t.flags & flag) != 0;
}

double row_v(int row, int lines) {
  return (2.0 * row + 1.0) / lines - 1.0;
}

RasterConfig small_config() {
  RasterConfig c;
  c.pixels_per_line = 16;
  c.lines = 6;
  c.line_rate_hz = 5.0;
  c.sample_rate_hz = 2000.0;
  c.overscan = 0.1;
  c.return_lines = 2;
  return c;
}

TEST(Raster, LineTimingFromLineRate) {
  RasterConfig c;
  c.pixels_per_line = 64;
  c.lines = 8;
  c.line_rate_hz = 2.0;
  c.sample_rate_hz = 10e3;
  c.return_lines = 2;
  const Raster r = Raster::make(c).value();
  const RasterTiming& t = r.timing();
  EXPECT_EQ(t.forward_samples, 2500u);
  EXPECT_EQ(t.backward_samples, 2500u);
  EXPECT_EQ(t.forward_image_samples, 2500u);  // no overscan: the whole stroke is image
  EXPECT_EQ(t.strokes_per_frame, 10u);
  EXPECT_EQ(t.frame_samples, 25000u);
  EXPECT_DOUBLE_EQ(t.line_rate_hz, 2.0);
  EXPECT_DOUBLE_EQ(t.frame_rate_hz, 0.4);

  // Line starts fall every 2500 samples, directions alternate, one frame start per frame.
  RasterState s;
  const Rendered o = render(r, s, 25000 + 5000);
  std::vector<std::size_t> starts, frames;
  for (std::size_t i = 0; i < o.tag.size(); ++i) {
    if (has(o.tag[i], RasterFlag::kLineStart)) starts.push_back(i);
    if (has(o.tag[i], RasterFlag::kFrameStart)) frames.push_back(i);
  }
  ASSERT_EQ(starts.size(), 12u);
  for (std::size_t j = 0; j < starts.size(); ++j) {
    EXPECT_EQ(starts[j], 2500 * j);
    EXPECT_EQ(has(o.tag[starts[j]], RasterFlag::kForward), j % 2 == 0) << j;
    EXPECT_EQ(o.tag[starts[j]].line, j % 10) << j;
  }
  EXPECT_EQ(frames, (std::vector<std::size_t>{0, 25000}));
  EXPECT_EQ(s.frame, 1u);
  EXPECT_EQ(s.stroke, 2u);
  EXPECT_EQ(s.sample, 0u);
}

// The speed ratio splits the cycle: backward three times as fast takes a quarter of it.
TEST(Raster, SpeedRatioSplitsTheCycle) {
  RasterConfig c = small_config();
  c.line_rate_hz = 1.0;
  c.sample_rate_hz = 8000.0;
  c.backward_speed_ratio = 3.0;
  c.overscan = 0.0;
  const Raster r = Raster::make(c).value();
  EXPECT_EQ(r.timing().forward_samples, 6000u);
  EXPECT_EQ(r.timing().backward_samples, 2000u);
  RasterState s;
  const Rendered o = render(r, s, 8000);
  const double fwd_step = o.u[1] - o.u[0], bwd_step = o.u[6001] - o.u[6000];
  EXPECT_NEAR(fwd_step, 2.0 / 6000, 1e-15);
  EXPECT_NEAR(bwd_step, -2.0 / 2000, 1e-15);
  EXPECT_NEAR(-bwd_step / fwd_step, 3.0, 1e-9);
}

// A tip speed over a line length sets the stroke time, overscan included.
TEST(Raster, TipSpeedSetsTheTiming) {
  RasterConfig c = small_config();
  c.line_rate_hz = 0.0;
  c.tip_speed_nm_s = 2000.0;
  c.line_length_nm = 1000.0;
  c.overscan = 0.25;  // the stroke is 1.5 lines long: 0.75 s forward
  c.sample_rate_hz = 4000.0;
  c.backward_speed_ratio = 2.0;
  const Raster r = Raster::make(c).value();
  EXPECT_EQ(r.timing().forward_samples, 3000u);
  EXPECT_EQ(r.timing().backward_samples, 1500u);
  // The image is two thirds of the stroke; where its edges fall between samples is rounding.
  EXPECT_NEAR(r.timing().forward_image_samples, 2000.0, 1.0);
  EXPECT_NEAR(r.timing().backward_image_samples, 1000.0, 1.0);
  EXPECT_DOUBLE_EQ(r.timing().stroke_extent, 1.5);
  // The realized tip speed over the image: 2 frame units are 1000 nm.
  RasterState s;
  const Rendered o = render(r, s, 2);
  EXPECT_NEAR((o.u[1] - o.u[0]) * 500.0 * c.sample_rate_hz, 2000.0, 1e-9);
}

// No idle stroke: every line of the frame, forward or backward, carries the full image row.
TEST(Raster, BothDirectionsAreImageLines) {
  const RasterConfig c = small_config();
  const Raster r = Raster::make(c).value();
  RasterState s;
  const Rendered o = render(r, s, r.timing().frame_samples);
  const int n = c.pixels_per_line;
  for (int line = 0; line < c.lines; ++line) {
    const bool fwd = line % 2 == 0;
    std::vector<std::uint32_t> pixels;
    for (std::size_t i = 0; i < o.tag.size(); ++i) {
      const RasterTag& t = o.tag[i];
      if (t.line != static_cast<std::uint32_t>(line)) continue;
      EXPECT_EQ(has(t, RasterFlag::kForward), fwd);
      EXPECT_FALSE(has(t, RasterFlag::kReturn));
      if (!has(t, RasterFlag::kImage)) {
        EXPECT_EQ(t.pixel, kNoPixel);
        continue;
      }
      EXPECT_EQ(o.v[i], row_v(line, c.lines)) << line;  // a staircase row: v exactly constant
      ASSERT_LT(t.pixel, static_cast<std::uint32_t>(n));
      const double lo = -1.0 + 2.0 * t.pixel / n, hi = -1.0 + 2.0 * (t.pixel + 1) / n;
      EXPECT_GE(o.u[i], lo - 1e-12) << line << " pixel " << t.pixel;
      EXPECT_LE(o.u[i], hi + 1e-12) << line << " pixel " << t.pixel;
      if (pixels.empty() || pixels.back() != t.pixel) pixels.push_back(t.pixel);
    }
    // Each pixel once, in the line's direction: 0 … N−1 forward, N−1 … 0 backward.
    ASSERT_EQ(pixels.size(), static_cast<std::size_t>(n)) << line;
    for (int p = 0; p < n; ++p)
      EXPECT_EQ(pixels[p], static_cast<std::uint32_t>(fwd ? p : n - 1 - p)) << line;
  }
}

// Pixels get whole samples: at least one each, counts differing by at most one, summing to the
// image part of the line — on random configurations.
TEST(Raster, PixelCountsAreEven) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    RasterConfig c;
    c.pixels_per_line = 1 + static_cast<int>(uni(rng) * 300);
    c.lines = 2 + 2 * static_cast<int>(uni(rng) * 3);
    c.line_rate_hz = 0.5 + 20.0 * uni(rng);
    c.backward_speed_ratio = 0.3 + 3.0 * uni(rng);
    c.overscan = uni(rng) < 0.3 ? 0.0 : 0.3 * uni(rng);
    // Between 1 and 5 samples per pixel in the faster direction.
    const double fast = std::max(c.backward_speed_ratio, 1.0 / c.backward_speed_ratio);
    c.sample_rate_hz = (1.5 + 4.0 * uni(rng)) * c.pixels_per_line * (1 + 2 * c.overscan) *
                       c.line_rate_hz * (1.0 + fast);
    const Raster r = Raster::make(c).value();
    RasterState s;
    const Rendered o = render(r, s, r.timing().frame_samples);
    for (int line = 0; line < c.lines; ++line) {
      std::vector<int> count(static_cast<std::size_t>(c.pixels_per_line), 0);
      int image = 0;
      for (std::size_t i = 0; i < o.tag.size(); ++i) {
        if (o.tag[i].line != static_cast<std::uint32_t>(line)) continue;
        if (has(o.tag[i], RasterFlag::kImage)) {
          ++count[o.tag[i].pixel];
          ++image;
        }
      }
      const auto [mn, mx] = std::minmax_element(count.begin(), count.end());
      EXPECT_GE(*mn, 1) << trial << " line " << line;
      EXPECT_LE(*mx - *mn, 1) << trial << " line " << line;
      EXPECT_EQ(static_cast<std::uint32_t>(image), line % 2 == 0
                                                       ? r.timing().forward_image_samples
                                                       : r.timing().backward_image_samples);
    }
  }
}

// In-image samples lie in −1…1, overscan samples beyond it, in the share the fraction asks.
TEST(Raster, OverscanFlags) {
  RasterConfig c = small_config();
  c.overscan = 0.1;  // the stroke runs over [−1.2, 1.2]
  c.sample_rate_hz = 6000.0;
  const Raster r = Raster::make(c).value();
  const double ue = r.timing().stroke_extent;
  EXPECT_DOUBLE_EQ(ue, 1.2);
  RasterState s;
  const Rendered o = render(r, s, r.timing().frame_samples);
  std::size_t over = 0, in_rows = 0;
  double u_max = 0.0;
  for (std::size_t i = 0; i < o.u.size(); ++i) {
    u_max = std::max(u_max, std::abs(o.u[i]));
    if (o.tag[i].line >= static_cast<std::uint32_t>(c.lines)) {
      EXPECT_FALSE(has(o.tag[i], RasterFlag::kImage));
      continue;
    }
    ++in_rows;
    if (has(o.tag[i], RasterFlag::kImage)) {
      EXPECT_LE(std::abs(o.u[i]), 1.0) << i;
    } else {
      ++over;
      EXPECT_GE(std::abs(o.u[i]), 1.0) << i;
    }
  }
  EXPECT_LE(u_max, ue);
  EXPECT_GT(u_max, 1.19);
  // 2·0.2 of the 2.4-long stroke is overscan: one sixth.
  EXPECT_NEAR(static_cast<double>(over) / in_rows, 1.0 / 6.0, 2.0 / r.timing().forward_samples);

  c.overscan = 0.0;
  const Raster r0 = Raster::make(c).value();
  RasterState s0;
  const Rendered o0 = render(r0, s0, r0.timing().frame_samples);
  for (std::size_t i = 0; i < o0.u.size(); ++i) {
    if (o0.tag[i].line < static_cast<std::uint32_t>(c.lines)) {
      EXPECT_TRUE(has(o0.tag[i], RasterFlag::kImage)) << i;
    }
  }
}

// The slow axis moves only in the overscan: continuously across each turn, half way at the turn.
TEST(Raster, SlowAxisStepsBetweenLinesInTheOverscan) {
  RasterConfig c = small_config();
  c.overscan = 0.05;
  c.backward_speed_ratio = 1.5;
  const Raster r = Raster::make(c).value();
  RasterState s;
  const Rendered o = render(r, s, r.timing().frame_samples + 10);
  const double row = 2.0 / c.lines;
  const double turn = 2.0 * (r.timing().stroke_extent - 1.0);
  // The largest move per sample: the row spacing over the turn's path, at the faster stroke.
  const double max_du = 2.0 * r.timing().stroke_extent / r.timing().backward_samples;
  const double max_dv = row * max_du / turn;
  for (std::size_t i = 1; i < o.v.size(); ++i) {
    EXPECT_LE(std::abs(o.v[i] - o.v[i - 1]), max_dv * (1 + 1e-9)) << i;
    if (has(o.tag[i], RasterFlag::kImage) && has(o.tag[i - 1], RasterFlag::kImage)) {
      EXPECT_EQ(o.v[i], o.v[i - 1]);
    }
    const RasterTag& t = o.tag[i];
    if (has(t, RasterFlag::kLineStart) && t.line >= 1 &&
        t.line < static_cast<std::uint32_t>(c.lines)) {
      EXPECT_NEAR(o.v[i], 0.5 * (row_v(t.line - 1, c.lines) + row_v(t.line, c.lines)), 1e-12);
    }
  }

  // Without overscan the slow axis steps by exactly one row at each line start.
  c.overscan = 0.0;
  const Raster r0 = Raster::make(c).value();
  RasterState s0;
  const Rendered o0 = render(r0, s0, r0.timing().frame_samples);
  for (std::size_t i = 1; i < o0.v.size(); ++i) {
    const RasterTag& t = o0.tag[i];
    if (t.line >= static_cast<std::uint32_t>(c.lines)) break;
    if (has(t, RasterFlag::kLineStart)) {
      EXPECT_NEAR(o0.v[i] - o0.v[i - 1], row, 1e-12) << i;
    } else {
      EXPECT_EQ(o0.v[i], o0.v[i - 1]) << i;
    }
  }
}

// At the frame end the fast axis keeps its triangle while the slow axis returns to the first
// row; the next frame begins with a forward line where the return ended.
TEST(Raster, ReturnBringsTheFrameBack) {
  RasterConfig c = small_config();
  c.lines = 5;
  c.return_lines = 3;
  const Raster r = Raster::make(c).value();
  RasterState s;
  const std::size_t frame = r.timing().frame_samples;
  const Rendered o = render(r, s, 2 * frame + 1);
  EXPECT_EQ(s.frame, 2u);
  std::size_t ends = 0, returns = 0;
  std::size_t last_image = 0;
  for (std::size_t i = 0; i < frame; ++i) {
    const RasterTag& t = o.tag[i];
    if (has(t, RasterFlag::kImage)) last_image = i;
    if (has(t, RasterFlag::kFrameEnd)) {
      ++ends;
      EXPECT_EQ(t.line, 4u);
      EXPECT_TRUE(has(t, RasterFlag::kImage));
    }
    if (has(t, RasterFlag::kReturn)) {
      ++returns;
      EXPECT_GE(t.line, 5u);
      EXPECT_LT(t.line, 8u);
      EXPECT_FALSE(has(t, RasterFlag::kImage));
      EXPECT_LE(o.v[i], o.v[i - 1]) << i;  // the return descends monotonically
    }
  }
  EXPECT_EQ(ends, 1u);
  EXPECT_TRUE(has(o.tag[last_image], RasterFlag::kFrameEnd));
  // Three strokes: backward, forward, backward (the last image line was forward).
  EXPECT_EQ(returns, 2u * r.timing().backward_samples + r.timing().forward_samples);
  // Frame two repeats frame one exactly.
  EXPECT_TRUE(has(o.tag[frame], RasterFlag::kFrameStart));
  EXPECT_TRUE(has(o.tag[frame], RasterFlag::kForward));
  EXPECT_EQ(o.u[frame], -r.timing().stroke_extent);
  for (std::size_t i = 0; i < frame; ++i) {
    ASSERT_EQ(o.u[i], o.u[i + frame]) << i;
    ASSERT_EQ(o.v[i], o.v[i + frame]) << i;
  }
  // The return path is continuous into the next frame's first row.
  const double row = 2.0 / c.lines;
  for (std::size_t i = 1; i < o.v.size(); ++i)
    EXPECT_LE(std::abs(o.v[i] - o.v[i - 1]), row) << i;
}

// Filling in blocks of any size gives the same samples as one big block, bit for bit.
TEST(Raster, ResumableAcrossArbitraryBlockSizes) {
  std::mt19937 rng(2024);
  RasterConfig c = small_config();
  c.backward_speed_ratio = 1.7;
  c.overscan = 0.13;
  c.lines = 7;
  c.return_lines = 1;
  const Raster r = Raster::make(c).value();
  const std::size_t total = r.timing().frame_samples * 5 / 2;
  RasterState whole;
  const Rendered ref = render(r, whole, total);

  for (int trial = 0; trial < 5; ++trial) {
    std::uniform_int_distribution<std::size_t> len(0, trial == 0 ? 3 : 700);
    Rendered got{std::vector<double>(total), std::vector<double>(total),
                 std::vector<RasterTag>(total)};
    RasterState s;
    for (std::size_t i = 0; i < total;) {
      const std::size_t n = std::min(len(rng), total - i);
      const std::size_t done =
          r.fill(s, {got.u.data() + i, n}, {got.v.data() + i, n}, {got.tag.data() + i, n});
      ASSERT_EQ(done, n);
      i += n;
    }
    EXPECT_EQ(s, whole);
    EXPECT_EQ(std::memcmp(got.u.data(), ref.u.data(), total * sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(got.v.data(), ref.v.data(), total * sizeof(double)), 0);
    for (std::size_t i = 0; i < total; ++i) {
      ASSERT_EQ(got.tag[i].line, ref.tag[i].line) << i;
      ASSERT_EQ(got.tag[i].pixel, ref.tag[i].pixel) << i;
      ASSERT_EQ(got.tag[i].flags, ref.tag[i].flags) << i;
    }
  }
}

// fill() stops at the shortest span.
TEST(Raster, FillsTheShortestSpan) {
  const Raster r = Raster::make(small_config()).value();
  std::vector<double> u(10), v(4);
  std::vector<RasterTag> t(7);
  RasterState s;
  EXPECT_EQ(r.fill(s, u, v, t), 4u);
  EXPECT_EQ(s.sample, 4u);
}

// A state kept across a reconfiguration to shorter lines restarts at the next frame instead of
// running past the end of its line.
TEST(Raster, ForeignStateRestartsAtTheNextFrame) {
  RasterConfig c = small_config();
  const Raster slow = Raster::make(c).value();
  c.line_rate_hz *= 4.0;
  const Raster fast = Raster::make(c).value();
  ASSERT_LT(fast.timing().forward_samples, slow.timing().forward_samples);
  RasterState s{3, 2, slow.timing().forward_samples - 1};
  const Rendered o = render(fast, s, 2);
  EXPECT_TRUE(has(o.tag[0], RasterFlag::kFrameStart));
  EXPECT_EQ(o.u[0], -fast.timing().stroke_extent);
  EXPECT_EQ(s, (RasterState{4, 0, 2}));
}

TEST(Raster, ValidationNamesTheField) {
  struct Case {
    void (*mutate)(RasterConfig&);
    const char* field;
  };
  const Case cases[] = {
      {[](RasterConfig& c) { c.pixels_per_line = 0; }, "pixels_per_line"},
      {[](RasterConfig& c) { c.lines = 70000; }, "lines"},
      {[](RasterConfig& c) { c.return_lines = 0; }, "return_lines"},
      {[](RasterConfig& c) { c.return_lines = 3; }, "return_lines"},  // 6 + 3 is odd
      {[](RasterConfig& c) { c.sample_rate_hz = NAN; }, "sample_rate_hz"},
      {[](RasterConfig& c) { c.sample_rate_hz = 50.0; }, "sample_rate_hz"},  // < 1 per pixel
      {[](RasterConfig& c) { c.backward_speed_ratio = 0.0; }, "backward_speed_ratio"},
      {[](RasterConfig& c) { c.overscan = -0.1; }, "overscan"},
      {[](RasterConfig& c) { c.line_rate_hz = -1.0; }, "line_rate_hz"},
      {[](RasterConfig& c) { c.tip_speed_nm_s = 100.0; }, "line_rate_hz"},  // both given
      {[](RasterConfig& c) { c.line_rate_hz = 0.0; }, "line_rate_hz"},      // neither given
      {[](RasterConfig& c) {
         c.line_rate_hz = 0.0;
         c.tip_speed_nm_s = 100.0;
       },
       "line_length_nm"},
      {[](RasterConfig& c) {
         c.line_rate_hz = 1e-3;  // 5e11 samples per line
         c.sample_rate_hz = 1e9;
       },
       "line_rate_hz"},
  };
  for (const Case& k : cases) {
    RasterConfig c = small_config();
    k.mutate(c);
    const auto r = Raster::make(c);
    ASSERT_FALSE(r.ok()) << k.field;
    EXPECT_EQ(r.error().field, k.field);
    EXPECT_FALSE(r.error().value.empty()) << k.field;
    EXPECT_FALSE(r.error().allowed.empty()) << k.field;
  }
  EXPECT_TRUE(Raster::make(small_config()).ok());
}

}  // namespace
}  // namespace spmscan
