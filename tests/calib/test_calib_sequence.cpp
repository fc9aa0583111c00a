// test_calib_sequence.cpp: the calibration drive stays within its limits and is tagged throughout.
#include <gtest/gtest.h>

#include <cmath>

#include "calib/calib_sequence.hpp"

namespace spmscan {
namespace {

TEST(CalibSequence, EveryStepWithinTheSlewAndTheRange) {
  const CalibLimits lim{.max_volts = 250.0, .slew_v_per_s = 2000.0, .sample_rate_hz = 5000.0};
  auto s = calib_sequence(lim, {.start_volts = 100.0, .major_hz = 5.0, .hold_s = 0.5});
  ASSERT_TRUE(s.ok()) << s.error().message();
  ASSERT_FALSE(s->drive.empty());
  EXPECT_DOUBLE_EQ(s->drive.front(), 100.0);
  const double dv = lim.slew_v_per_s / lim.sample_rate_hz;
  double worst = 0.0;
  for (std::size_t i = 0; i < s->drive.size(); ++i) {
    EXPECT_LE(std::abs(s->drive[i]), lim.max_volts + 1e-9) << "sample " << i;
    if (i > 0) worst = std::max(worst, std::abs(s->drive[i] - s->drive[i - 1]));
  }
  EXPECT_LE(worst, dv * (1.0 + 1e-9));
  EXPECT_GT(worst, 0.5 * dv);  // the moves do run at the slew limit
  // 5 Hz at 250 V would need 7.9 kV/s: the major loop was slowed to fit the slew limit.
  EXPECT_LT(s->major_hz, 2000.0 / (2.0 * M_PI * 250.0));
  EXPECT_NEAR(s->duration_s, s->drive.size() / lim.sample_rate_hz, 1e-12);
}

TEST(CalibSequence, SegmentsCoverEverySampleInOrder) {
  auto s = calib_sequence({}, {.hold_s = 0.2});
  ASSERT_TRUE(s.ok());
  std::size_t next = 0;
  for (const auto& seg : s->segments) {
    EXPECT_EQ(seg.begin, next) << calib_segment_kind_name(seg.kind) << " " << seg.index;
    EXPECT_GT(seg.end, seg.begin);
    next = seg.end;
  }
  EXPECT_EQ(next, s->drive.size());
  const CalibSequenceOptions o;
  EXPECT_EQ(s->of_kind(CalibSegmentKind::kMajorLoop).size(), std::size_t(o.recorded_cycles));
  EXPECT_EQ(s->of_kind(CalibSegmentKind::kMinorLoop).size(), 1u);
  EXPECT_EQ(s->of_kind(CalibSegmentKind::kReversalCurve).size(), 2 * o.reversal_points.size());
  const auto holds = s->of_kind(CalibSegmentKind::kHold);
  ASSERT_EQ(holds.size(), o.hold_levels.size() + 1);  // the hold at 0 V first
  for (std::size_t j = 0; j < holds.size(); ++j) {
    EXPECT_EQ(holds[j].index, static_cast<int>(j));
    const double level = j == 0 ? 0.0 : o.hold_levels[j - 1] * 300.0;
    for (std::size_t i = holds[j].begin; i < holds[j].end; ++i)
      ASSERT_DOUBLE_EQ(s->drive[i], level);
  }
  // The major cycles and the decaying triangle start at the lower saturation point, the
  // reversal curves at the one they are named for.
  for (const auto& seg : s->of_kind(CalibSegmentKind::kMajorLoop))
    EXPECT_EQ(seg.start_at, -1);
  const auto minor = s->of_kind(CalibSegmentKind::kMinorLoop).front();
  EXPECT_DOUBLE_EQ(s->drive[minor.begin - 1], -300.0);
  for (const auto& seg : s->of_kind(CalibSegmentKind::kReversalCurve))
    EXPECT_DOUBLE_EQ(s->drive[seg.end - 1], seg.start_at * 300.0);
}

// Closed minor loops at several centres and amplitudes, each from the lower saturation point up
// the ascending branch, then cycled between centre ± amplitude, the way a window scan runs.
TEST(CalibSequence, CentredLoopsFromTheLowerSaturationPoint) {
  const CalibSequenceOptions o;
  auto s = calib_sequence({}, o);
  ASSERT_TRUE(s.ok());
  const auto loops = s->of_kind(CalibSegmentKind::kCentredLoop);
  ASSERT_EQ(loops.size(), o.loop_centres.size() * o.loop_amplitudes.size());
  std::size_t k = 0;
  for (double c : o.loop_centres) {
    for (double a : o.loop_amplitudes) {
      const CalibSegment& seg = loops[k++];
      EXPECT_EQ(seg.start_at, -1);
      EXPECT_DOUBLE_EQ(s->drive[seg.begin - 1], -300.0);
      double lo = 1e9, hi = -1e9;
      int reversals = 0;
      for (std::size_t i = seg.begin + 1; i + 1 < seg.end; ++i) {
        const double d0 = s->drive[i] - s->drive[i - 1], d1 = s->drive[i + 1] - s->drive[i];
        reversals += d0 * d1 < 0.0;
        if (reversals > 0) lo = std::min(lo, s->drive[i]), hi = std::max(hi, s->drive[i]);
      }
      EXPECT_NEAR(hi, 300.0 * (c + a), 1e-9);
      EXPECT_NEAR(lo, 300.0 * (c - a), 1e-9);
      EXPECT_GE(reversals, 2 * o.loop_cycles - 1);
    }
  }
  EXPECT_STREQ(calib_segment_kind_name(CalibSegmentKind::kCentredLoop), "centred_loop");
  EXPECT_EQ(calib_sequence({}, {.loop_centres = {0.9}}).error().field, "options.loop_centres[0]");
  EXPECT_EQ(calib_sequence({}, {.loop_amplitudes = {0.0}}).error().field,
            "options.loop_amplitudes[0]");
}

TEST(CalibSequence, RejectsBadLimitsAndOptionsByName) {
  EXPECT_EQ(calib_sequence({.max_volts = 0.0}).error().field, "limits.max_volts");
  EXPECT_EQ(calib_sequence({.slew_v_per_s = NAN}).error().field, "limits.slew_v_per_s");
  EXPECT_EQ(calib_sequence({.sample_rate_hz = 1.0}).error().field, "limits.sample_rate_hz");
  EXPECT_EQ(calib_sequence({}, {.start_volts = 400.0}).error().field, "options.start_volts");
  EXPECT_EQ(calib_sequence({}, {.recorded_cycles = 0}).error().field, "options.recorded_cycles");
  auto e = calib_sequence({}, {.hold_levels = {0.5, 1.5}});
  EXPECT_EQ(e.error().field, "options.hold_levels[1]");
  EXPECT_EQ(e.error().value, "1.5");
  EXPECT_EQ(calib_sequence({}, {.reversal_points = {1.0}}).error().field,
            "options.reversal_points[0]");
  EXPECT_EQ(calib_sequence({}, {.hold_levels = {}}).error().field, "options.hold_levels");
}

}  // namespace
}  // namespace spmscan
