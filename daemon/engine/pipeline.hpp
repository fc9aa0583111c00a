// pipeline.hpp: the RT stages — the per-block kernels as plain functions over spans, and the
// slew rule — the same code renders a frame offline (range check reference, benchmarks) and runs
// in the RT thread. The API thread's range check is frame_range.hpp.
#pragma once

#include <cstdint>
#include <span>

#include "engine/snapshot.hpp"
#include "scan/window.hpp"

namespace spmscan::engine {

/// Window stage: axis targets of a block whose window moves from w0 (before the block) to w1
/// (at its end) and whose drift offset moves from off0 to off1; sample i is blended towards w1
/// by (i + 1)/n, so slewed changes reach the targets as ramps, not per-block steps. With
/// `moving` false it is w1.map(u, v, off1, x, y).
void map_targets(const Window& w0, const Window& w1, AxisNm off0, AxisNm off1, bool moving,
                 std::span<const double> u, std::span<const double> v, std::span<double> x,
                 std::span<double> y);

/// Uncompensated drive of a block: x[i] = x0 + (y[i] − y0)·bx/by.
void linear_drive(const LinearGain& g, std::span<const double> y, std::span<double> x);

/// HCE cross-fade: out[i] = w·comp[i] + (1 − w)·lin[i], w moving by `step` per sample towards
/// `target` (0 or 1). Returns w after the block.
double crossfade(std::span<const double> comp, std::span<const double> lin, double w, double target,
                 double step, std::span<double> out);

/// crossfade() settled on the compensated drive (w = target = 1), bit for bit, without the
/// linear drive's pass: out[i] = comp[i] + 0·lin[i], i.e. comp[i] but for the sign of a zero.
void compensated_drive(const LinearGain& g, std::span<const double> y, std::span<const double> comp,
                       std::span<double> out);

/// Z stage: z[i] = gain·plane(u[i], v[i]) (V), the sample plane under the frame point.
void plane_drive(const Window& w, double gain, std::span<const double> u, std::span<const double> v,
                 std::span<double> z);

/// What the limits stage did to a block of one channel.
struct LimitStats {
  std::uint32_t clamped = 0;       ///< samples outside [lo, hi], clamped
  std::uint32_t slew_limited = 0;  ///< samples that moved more than max_step, limited
};

/// Limits stage of one channel, in place: clamp to [lo, hi], then limit each step from the
/// previous output (*prev, updated) to ±max_step. The slew stage comes last, so the output
/// never steps by more than max_step, whatever the stages before did.
LimitStats limit_channel(std::span<double> v, double lo, double hi, double max_step, double* prev);

/// The largest step of a channel's output from one sample to the next: slew_V_per_s divided by
/// the sample rate (V). The limits stage limits every step to it; a played drive must keep to it.
inline double slew_step_V(const ChannelLimits& l, double sample_rate_hz) {
  return l.slew_V_per_s / sample_rate_hz;
}

/// Moves *cur towards target by at most max_step; true while it had to limit. The one slew
/// rule: outputs, limits, cross-fade weight and window sizes all move by it.
bool slew_towards(double* cur, double target, double max_step);
/// The same for a point, along the straight line (window centre, drift offset).
bool slew_point(AxisNm* cur, AxisNm target, double max_step);

}  // namespace spmscan::engine
