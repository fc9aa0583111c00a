// calib_sequence.cpp: building the drive of a calibration run segment by segment.
#include "calib/calib_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "model/param_check.hpp"

namespace spmscan {
using check::bad;
using check::within;

const char* calib_segment_kind_name(CalibSegmentKind k) {
  switch (k) {
    case CalibSegmentKind::kMove:
      return "move";
    case CalibSegmentKind::kSettle:
      return "settle";
    case CalibSegmentKind::kMajorLoop:
      return "major_loop";
    case CalibSegmentKind::kMinorLoop:
      return "minor_loop";
    case CalibSegmentKind::kReversalCurve:
      return "reversal_curve";
    case CalibSegmentKind::kHold:
      return "hold";
    case CalibSegmentKind::kCentredLoop:
      return "centred_loop";
  }
  return "?";
}

std::vector<CalibSegment> CalibSequence::of_kind(CalibSegmentKind k) const {
  std::vector<CalibSegment> r;
  for (const auto& s : segments)
    if (s.kind == k) r.push_back(s);
  return r;
}

namespace {

// The centred loops: amplitudes, then centres within the range with the largest amplitude.
std::optional<ParamError> check_loops(const CalibSequenceOptions& o) {
  double widest = 0.0;
  for (std::size_t i = 0; i < o.loop_amplitudes.size(); ++i) {
    const double a = o.loop_amplitudes[i];
    if (!within(a, 0.01, 1.0)) {
      return bad("options.loop_amplitudes[" + std::to_string(i) + "]", a, "0.01 … 1 (of max)");
    }
    widest = std::max(widest, a);
  }
  for (std::size_t i = 0; i < o.loop_centres.size(); ++i) {
    const double c = o.loop_centres[i];
    if (!(std::abs(c) + widest <= 1.0)) {
      return bad("options.loop_centres[" + std::to_string(i) + "]", c,
                 "|centre| + the largest loop amplitude ≤ 1 (of max)");
    }
  }
  if (!(o.loop_cycles >= 1 && o.loop_cycles <= 20)) {
    return bad("options.loop_cycles", o.loop_cycles, "1 … 20");
  }
  return std::nullopt;
}

std::optional<ParamError> check_input(const CalibLimits& l, const CalibSequenceOptions& o) {
  if (!within(l.max_volts, 1e-3, 1e4)) return bad("limits.max_volts", l.max_volts, "1e-3 … 1e4 V");
  if (!within(l.slew_v_per_s, 1e-3, 1e9)) {
    return bad("limits.slew_v_per_s", l.slew_v_per_s, "1e-3 … 1e9 V/s");
  }
  if (!within(l.sample_rate_hz, 10.0, 1e7)) {
    return bad("limits.sample_rate_hz", l.sample_rate_hz, "10 … 1e7 Hz");
  }
  if (!(std::abs(o.start_volts) <= l.max_volts)) {
    return bad("options.start_volts", o.start_volts, "within ±limits.max_volts");
  }
  if (!within(o.major_hz, 1e-4, 1e4)) return bad("options.major_hz", o.major_hz, "1e-4 … 1e4 Hz");
  if (!(o.settle_cycles >= 0 && o.settle_cycles <= 100)) {
    return bad("options.settle_cycles", o.settle_cycles, "0 … 100");
  }
  if (!(o.recorded_cycles >= 1 && o.recorded_cycles <= 100)) {
    return bad("options.recorded_cycles", o.recorded_cycles, "1 … 100");
  }
  if (!(o.minor_turns >= 2 && o.minor_turns <= 50)) {
    return bad("options.minor_turns", o.minor_turns, "2 … 50");
  }
  if (!within(o.minor_decay, 0.1, 0.95)) {
    return bad("options.minor_decay", o.minor_decay, "0.1 … 0.95");
  }
  for (std::size_t i = 0; i < o.reversal_points.size(); ++i) {
    const double r = o.reversal_points[i];
    if (!(r > -1.0 && r < 1.0)) {
      return bad("options.reversal_points[" + std::to_string(i) + "]", r, "−1 < r < 1 (of max)");
    }
  }
  if (auto e = check_loops(o)) return e;
  if (o.hold_levels.empty()) return bad("options.hold_levels", 0, "at least one level");
  for (std::size_t i = 0; i < o.hold_levels.size(); ++i) {
    if (!within(o.hold_levels[i], -1.0, 1.0)) {
      return bad("options.hold_levels[" + std::to_string(i) + "]", o.hold_levels[i],
                 "−1 … 1 (of max)");
    }
  }
  if (!within(o.hold_s, 0.01, 1e4)) return bad("options.hold_s", o.hold_s, "0.01 … 1e4 s");
  if (!within(o.rest_s, 0.0, 1e4)) return bad("options.rest_s", o.rest_s, "0 … 1e4 s");
  return std::nullopt;
}

// Appends samples and their segments.
struct Builder {
  CalibSequence& s;
  double dv;  // the largest step a sample may make, V
  int count[7] = {};

  double last() const { return s.drive.empty() ? 0.0 : s.drive.back(); }
  void close(CalibSegmentKind k, std::size_t begin, int start_at = 0) {
    if (s.drive.size() > begin) {
      s.segments.push_back({k, count[static_cast<int>(k)]++, begin, s.drive.size(), start_at});
    }
  }
  // The samples of a ramp from last() to v at `step` V per sample (≤ dv), ending exactly at v.
  void ramp(double v, double step) {
    const double from = last();
    const auto n = static_cast<std::size_t>(std::ceil(std::abs(v - from) / step - 1e-9));
    for (std::size_t i = 1; i <= n; ++i)
      s.drive.push_back(from + (v - from) * static_cast<double>(i) / static_cast<double>(n));
  }
  void move(double v) {
    const std::size_t b = s.drive.size();
    ramp(v, dv);
    close(CalibSegmentKind::kMove, b);
  }
  void hold(double v, double seconds, CalibSegmentKind k, int start_at = 0) {
    const std::size_t b = s.drive.size();
    const auto n = static_cast<std::size_t>(std::llround(seconds * s.sample_rate_hz));
    s.drive.insert(s.drive.end(), n, v);
    close(k, b, start_at);
  }
};

// One major cycle −max·cos(2π f t), starting and ending at −max.
void major_cycle(Builder& b, double vmax, CalibSegmentKind k) {
  const std::size_t begin = b.s.drive.size();
  const auto n = static_cast<std::size_t>(std::llround(b.s.sample_rate_hz / b.s.major_hz));
  for (std::size_t i = 1; i <= n; ++i)
    b.s.drive.push_back(-vmax * std::cos(2.0 * M_PI * static_cast<double>(i) / n));
  b.close(k, begin, -1);
}

}  // namespace

Result<CalibSequence> calib_sequence(const CalibLimits& l, const CalibSequenceOptions& o) {
  if (auto e = check_input(l, o)) return *e;
  CalibSequence s;
  s.sample_rate_hz = l.sample_rate_hz;
  // The cosine's steepest slope 2π·f·max stays within the slew limit (with 1 % to spare).
  s.major_hz = std::min(o.major_hz, 0.99 * l.slew_v_per_s / (2.0 * M_PI * l.max_volts));
  Builder b{s, l.slew_v_per_s / l.sample_rate_hz};
  const double vmax = l.max_volts;
  s.drive.push_back(o.start_volts);  // sample 0: where the drive is
  b.close(CalibSegmentKind::kMove, 0);
  b.move(-vmax);
  b.hold(-vmax, o.rest_s, CalibSegmentKind::kSettle, -1);
  for (int c = 0; c < o.settle_cycles; ++c)
    major_cycle(b, vmax, CalibSegmentKind::kSettle);
  for (int c = 0; c < o.recorded_cycles; ++c)
    major_cycle(b, vmax, CalibSegmentKind::kMajorLoop);
  // The decaying triangle from −max at the major loop's mean speed 4·max·f.
  const double tri = std::min(b.dv, 4.0 * vmax * s.major_hz / l.sample_rate_hz);
  std::size_t begin = s.drive.size();
  for (int k = 0; k < o.minor_turns; ++k)
    b.ramp((k % 2 == 0 ? 1.0 : -1.0) * vmax * std::pow(o.minor_decay, k + 1), tri);
  b.close(CalibSegmentKind::kMinorLoop, begin, -1);
  // First-order reversal curves from both saturation points.
  for (double side : {-1.0, 1.0}) {
    b.move(side * vmax);
    for (double r : o.reversal_points) {
      begin = s.drive.size();
      b.ramp(r * vmax, tri);
      b.ramp(side * vmax, tri);
      b.close(CalibSegmentKind::kReversalCurve, begin, static_cast<int>(side));
    }
  }
  // Closed minor loops about each centre, each from the lower saturation point.
  for (double c : o.loop_centres) {
    for (double a : o.loop_amplitudes) {
      b.move(-vmax);
      begin = s.drive.size();
      b.ramp((c + a) * vmax, tri);
      for (int k = 0; k < o.loop_cycles; ++k) {
        b.ramp((c - a) * vmax, tri);
        b.ramp((c + a) * vmax, tri);
      }
      b.close(CalibSegmentKind::kCentredLoop, begin, -1);
    }
  }
  // Steps and holds, from a hold at 0 V.
  b.move(0.0);
  b.hold(0.0, o.hold_s, CalibSegmentKind::kHold);
  for (double level : o.hold_levels) {
    b.move(level * vmax);
    b.hold(level * vmax, o.hold_s, CalibSegmentKind::kHold);
  }
  s.duration_s = static_cast<double>(s.drive.size()) / l.sample_rate_hz;
  return s;
}

}  // namespace spmscan
