// pipeline.cpp: the window, linear, cross-fade, plane and limits stages, and the offline
// frame render of the range check.
#include "engine/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace spmscan::engine {
namespace {

constexpr std::size_t kChunk = 1024;
// Samples the range check renders at most per frame; the rate is reduced to fit.
constexpr double kCheckFrameSamples = 1 << 17;
constexpr double kApproachSamples = 512;

std::string volts(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// The trajectory of s at a rate at which one frame takes about kCheckFrameSamples, or its own
// when that is fewer or the reduced rate does not validate (too few samples per pixel).
Trajectory check_trajectory(const Snapshot& s) {
  const double n = static_cast<double>(s.trajectory.frame_samples());
  if (n <= kCheckFrameSamples) return s.trajectory;
  TrajectoryConfig c = s.trajectory.config();
  const double rate = c.frame.sample_rate_hz;
  for (double f = kCheckFrameSamples / n; f < 1.0; f *= 2.0) {
    c.frame.sample_rate_hz = rate * f;
    auto t = Trajectory::make(c);
    if (t) return t.value();
  }
  return s.trajectory;
}

struct Extent {
  double lo = INFINITY, hi = -INFINITY;
  void add(std::span<const double> v) {
    for (double x : v) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
};

}  // namespace

void map_targets(const Window& w0, const Window& w1, AxisNm off0, AxisNm off1, bool moving,
                 std::span<const double> u, std::span<const double> v, std::span<double> x,
                 std::span<double> y) {
  w1.map(u, v, off1, x, y);
  if (!moving) return;
  const std::size_t n = std::min({u.size(), v.size(), x.size(), y.size()});
  const double inv = 1.0 / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const AxisNm a = w0.at(u[i], v[i]);
    const double f = static_cast<double>(i + 1) * inv;
    x[i] = f * x[i] + (1.0 - f) * (a.x + off0.x);
    y[i] = f * y[i] + (1.0 - f) * (a.y + off0.y);
  }
}

void linear_drive(const LinearGain& g, std::span<const double> y, std::span<double> x) {
  const std::size_t n = std::min(y.size(), x.size());
  for (std::size_t i = 0; i < n; ++i)
    x[i] = g.x0 + (y[i] - g.y0) * g.v_per_nm;
}

double crossfade(std::span<const double> comp, std::span<const double> lin, double w, double target,
                 double step, std::span<double> out) {
  const std::size_t n = std::min({comp.size(), lin.size(), out.size()});
  for (std::size_t i = 0; i < n; ++i) {
    slew_towards(&w, target, step);
    out[i] = w * comp[i] + (1.0 - w) * lin[i];
  }
  return w;
}

void plane_drive(const Window& w, double gain, std::span<const double> u, std::span<const double> v,
                 std::span<double> z) {
  w.plane(u, v, z);
  const std::size_t n = std::min({u.size(), v.size(), z.size()});
  for (std::size_t i = 0; i < n; ++i)
    z[i] *= gain;
}

bool slew_towards(double* cur, double target, double max_step) {
  const double d = target - *cur;
  if (d > max_step) {
    *cur += max_step;
    return true;
  }
  if (d < -max_step) {
    *cur -= max_step;
    return true;
  }
  *cur = target;
  return false;
}

LimitStats limit_channel(std::span<double> v, double lo, double hi, double max_step, double* prev) {
  LimitStats st;
  double p = *prev;
  for (double& x : v) {
    if (x < lo || x > hi || std::isnan(x)) {
      ++st.clamped;
      x = std::isnan(x) ? p : std::clamp(x, lo, hi);
    }
    double out = p;
    st.slew_limited += slew_towards(&out, x, max_step);
    x = out;
    p = out;
  }
  *prev = p;
  return st;
}

RangeCheck frame_range(const Snapshot& s, AxisNm off) {
  const Trajectory t = check_trajectory(s);
  std::array<HceAxis, 2> hce = s.hce;
  hce[0].reset(-1.0);
  hce[1].reset(-1.0);
  const bool comp = s.settings.hce_enabled;
  const double gain = s.settings.z_volts_per_nm;
  Extent ext[3];

  double u[kChunk], v[kChunk], tx[kChunk], ty[kChunk], dx[kChunk], dy[kChunk], z[kChunk];
  RasterTag tag[kChunk];
  // The approach: both targets rise from the lower saturation point to the frame's first one.
  double u0 = 0, v0 = 0;
  t.start_point(&u0, &v0);
  const AxisNm start = s.window.at(u0, v0);
  const double sx = hce[0].y_min(), sy = hce[1].y_min();
  for (int i = 0; i < kApproachSamples; ++i) {
    const double f = (i + 1) / kApproachSamples;
    tx[i] = sx + f * (start.x + off.x - sx);
    ty[i] = sy + f * (start.y + off.y - sy);
  }
  const std::size_t na = static_cast<std::size_t>(kApproachSamples);
  std::span<double> ax{tx, na}, ay{ty, na};
  if (comp) {
    hce[0].drive_block(ax, {dx, na});
    hce[1].drive_block(ay, {dy, na});
  } else {
    linear_drive(s.linear[0], ax, {dx, na});
    linear_drive(s.linear[1], ay, {dy, na});
  }
  ext[0].add({dx, na});
  ext[1].add({dy, na});
  // The correction holds the lower saturation drive, whether or not HCE is on.
  const double sat[2] = {hce[0].inverse().saturation_drive(-1.0),
                         hce[1].inverse().saturation_drive(-1.0)};
  ext[0].add({&sat[0], 1});
  ext[1].add({&sat[1], 1});
  const double z0 = gain * s.window.plane_at(u0, v0);
  ext[2].add({&z0, 1});

  TrajectoryState st{};
  const std::uint64_t total = 2 * t.frame_samples();
  for (std::uint64_t done = 0; done < total;) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kChunk, total - done));
    const std::size_t got = t.fill(st, {u, n}, {v, n}, {tag, n});
    if (got == 0) break;
    done += got;
    s.window.map({u, got}, {v, got}, off, {tx, got}, {ty, got});
    if (comp) {
      hce[0].drive_block({tx, got}, {dx, got});
      hce[1].drive_block({ty, got}, {dy, got});
    } else {
      linear_drive(s.linear[0], {tx, got}, {dx, got});
      linear_drive(s.linear[1], {ty, got}, {dy, got});
    }
    plane_drive(s.window, gain, {u, got}, {v, got}, {z, got});
    ext[0].add({dx, got});
    ext[1].add({dy, got});
    ext[2].add({z, got});
  }
  RangeCheck r;
  for (int c = 0; c < 3; ++c) {
    r.min_V[c] = ext[c].lo;
    r.max_V[c] = ext[c].hi;
    const ChannelLimits& l = s.settings.limits.channel[c];
    r.ok = r.ok && ext[c].lo >= l.min_V && ext[c].hi <= l.max_V;
  }
  return r;
}

Result<RangeCheck> check_frame_range(const Snapshot& s, AxisNm drift_offset) {
  const RangeCheck r = frame_range(s, drift_offset);
  if (r.ok) return r;
  static constexpr const char* kUpper[3] = {"X", "Y", "Z"};
  static constexpr const char* kLower[3] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) {
    const ChannelLimits& l = s.settings.limits.channel[c];
    const std::string lim = std::string("limits.") + kLower[c];
    const std::string allowed = "[" + volts(l.min_V) + ", " + volts(l.max_V) + "] V (" + lim + ")";
    if (r.max_V[c] > l.max_V) {
      return ParamError{"frame", volts(r.max_V[c]) + " V", allowed,
                        std::string(kUpper[c]) + " drive reaches " + volts(r.max_V[c]) + " V, " +
                            volts(r.max_V[c] - l.max_V) + " V above " + lim + ".max_V"};
    }
    if (r.min_V[c] < l.min_V) {
      return ParamError{"frame", volts(r.min_V[c]) + " V", allowed,
                        std::string(kUpper[c]) + " drive reaches " + volts(r.min_V[c]) + " V, " +
                            volts(l.min_V - r.min_V[c]) + " V below " + lim + ".min_V"};
    }
  }
  return r;
}

}  // namespace spmscan::engine
