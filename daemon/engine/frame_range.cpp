// frame_range.cpp: the range check from turning points and branch extremes, its full-render
// reference, and the limits' error message.
#include "engine/frame_range.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "engine/pipeline.hpp"

namespace spmscan::engine {
namespace {

constexpr std::size_t kChunk = 1024;
constexpr double kApproachSamples = 512;
// Grid cells in α (s = sin α) over a branch that bracket its drive's critical points; the drive
// is a trigonometric polynomial of low degree in α, whose extremes lie far more than a cell apart.
constexpr int kCritCells = 2048;
constexpr double kPi = std::numbers::pi;
// Split weights whose critical points are cached per axis; beyond, an affine bound is used.
constexpr std::size_t kMaxCachedWeights = 32;

std::string volts(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

struct Extent {
  double lo = INFINITY, hi = -INFINITY;
  void add(double x) {
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  void add(std::span<const double> v) {
    for (double x : v)
      add(x);
  }
};

// Range of X(s) = inverse.drive_unit(s, dir, w) over intervals of s: its ends and its critical
// points inside, found once per (dir, w) on a grid in α and refined by golden section.
class BranchExtremes {
 public:
  BranchExtremes(const HceInverse& inv, std::uint64_t* work) : inv_(inv), work_(work) {}

  // Range of X over [s0, s1] ⊂ [−1, 1] (s0 ≤ s1) on the branch (dir, w).
  void range(double s0, double s1, double dir, double w, double* lo, double* hi) {
    if (w == 1.0 || w == 0.0 || cache_.size() < kMaxCachedWeights || find(dir, w)) {
      exact(crit(dir, w), s0, s1, dir, w, lo, hi);
      return;
    }
    // Beyond the cache: the grid of X_w = X_0 + w·(X_1 − X_0) over the interval's cells, each
    // extreme refined on X itself.
    const std::vector<double>& g0 = grid(dir, 0.0);
    const std::vector<double>& g1 = grid(dir, 1.0);
    const double x0 = x(s0, dir, w), x1 = x(s1, dir, w);
    *lo = std::min(x0, x1);
    *hi = std::max(x0, x1);
    const double a0 = std::asin(s0), a1 = std::asin(s1);
    const int i0 = std::max(1, static_cast<int>(std::floor(cell_of(a0))));
    const int i1 = std::min(kCritCells - 1, static_cast<int>(std::ceil(cell_of(a1))));
    auto f = [&](int i) { return g0[i] + w * (g1[i] - g0[i]); };
    for (int i = i0; i <= i1; ++i) {
      const double d0 = f(i) - f(i - 1), d1 = f(i + 1) - f(i);
      const bool peak = d0 > 0.0 && d1 <= 0.0, dip = d0 < 0.0 && d1 >= 0.0;
      if (!peak && !dip) continue;
      const double a = std::max(a0, alpha(i - 1)), b = std::min(a1, alpha(i + 1));
      if (!(a < b)) continue;
      const double xc = x(s_of(golden(a, b, dir, w, peak)), dir, w);
      *lo = std::min(*lo, xc);
      *hi = std::max(*hi, xc);
    }
  }

 private:
  struct Entry {
    double dir, w;
    std::vector<double> s;  // critical points, ascending
  };

  double x(double s, double dir, double w) {
    ++*work_;
    return inv_.drive_unit(s, dir, w);
  }

  const std::vector<double>* find(double dir, double w) const {
    for (const Entry& e : cache_) {
      if (e.dir == dir && e.w == w) return &e.s;
    }
    return nullptr;
  }

  static double alpha(int i) { return -0.5 * kPi + kPi * i / kCritCells; }
  static double cell_of(double a) { return (a + 0.5 * kPi) * kCritCells / kPi; }
  static double s_of(double a) { return std::clamp(std::sin(a), -1.0, 1.0); }

  // X(sin α) on the grid α_i, i = 0 … kCritCells.
  const std::vector<double>& grid(double dir, double w) {
    for (const auto& [d, ww, g] : grids_) {
      if (d == dir && ww == w) return g;
    }
    std::vector<double> g(kCritCells + 1);
    for (int i = 0; i <= kCritCells; ++i)
      g[i] = x(s_of(alpha(i)), dir, w);
    grids_.push_back({dir, w, std::move(g)});
    return std::get<2>(grids_.back());
  }

  // The α of the extreme (a peak, else a dip) of X on [a, b], by golden section.
  double golden(double a, double b, double dir, double w, bool peak) {
    const double sign = peak ? -1.0 : 1.0;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - g * (b - a), d = a + g * (b - a);
    double fc = sign * x(s_of(c), dir, w), fd = sign * x(s_of(d), dir, w);
    for (int it = 0; it < 48; ++it) {
      if (fc < fd) {
        b = d;
        d = c;
        fd = fc;
        c = b - g * (b - a);
        fc = sign * x(s_of(c), dir, w);
      } else {
        a = c;
        c = d;
        fc = fd;
        d = a + g * (b - a);
        fd = sign * x(s_of(d), dir, w);
      }
    }
    return 0.5 * (a + b);
  }

  // The critical points of X on (−1, 1), ascending: the grid's extremes refined.
  const std::vector<double>& crit(double dir, double w) {
    if (const auto* s = find(dir, w)) return *s;
    Entry e{dir, w, {}};
    std::vector<double> xs(kCritCells + 1);
    for (int i = 0; i <= kCritCells; ++i)
      xs[i] = x(s_of(alpha(i)), dir, w);
    for (int i = 1; i < kCritCells; ++i) {
      const double d0 = xs[i] - xs[i - 1], d1 = xs[i + 1] - xs[i];
      const bool peak = d0 > 0.0 && d1 <= 0.0, dip = d0 < 0.0 && d1 >= 0.0;
      if (peak || dip) e.s.push_back(s_of(golden(alpha(i - 1), alpha(i + 1), dir, w, peak)));
    }
    std::sort(e.s.begin(), e.s.end());
    cache_.push_back(std::move(e));
    return cache_.back().s;
  }

  void exact(const std::vector<double>& crit, double s0, double s1, double dir, double w,
             double* lo, double* hi) {
    const double x0 = x(s0, dir, w), x1 = x(s1, dir, w);
    *lo = std::min(x0, x1);
    *hi = std::max(x0, x1);
    for (auto it = std::upper_bound(crit.begin(), crit.end(), s0); it != crit.end() && *it < s1;
         ++it) {
      const double xc = x(*it, dir, w);
      *lo = std::min(*lo, xc);
      *hi = std::max(*hi, xc);
    }
  }

  const HceInverse& inv_;
  std::uint64_t* work_;
  std::deque<Entry> cache_;  // deques: references stay valid as they grow
  std::deque<std::tuple<double, double, std::vector<double>>> grids_;
};

// One axis fed monotone stretches of its target: the HCE (or the linear drive) and the range of
// the drive along them.
class AxisSweep {
 public:
  AxisSweep(HceAxis* hce, const LinearGain& lin, bool comp, std::uint64_t* work)
      : hce_(hce), lin_(lin), comp_(comp), work_(work), branches_(hce->inverse(), work) {}

  // The target moves monotonically from the last one to y (the first call: y alone); with
  // `adjacent` the two are consecutive samples, and no drive lies between them.
  void to(double y, bool adjacent = false) {
    if (!comp_) {
      ext.add(lin_.x0 + (y - lin_.y0) * lin_.v_per_nm);
      return;
    }
    const double from = last_;
    last_ = y;
    if (!started_ || y == from || adjacent) {
      started_ = true;
      add(hce_->drive(y));
      return;
    }
    // Where the branch may change along the stretch: the memory's turning points and the
    // saturation levels inside it (a wipe-out happens only there).
    const double d = y > from ? 1.0 : -1.0;
    splits_.clear();
    const TurningPointMemory& mem = hce_->memory();
    auto inside = [&](double p) { return d * (p - from) > 0.0 && d * (y - p) > 0.0; };
    for (int i = 0; i < mem.depth(); ++i) {
      if (inside(mem.turning_point(i).y)) splits_.push_back(mem.turning_point(i).y);
    }
    for (double p : {hce_->y_min(), hce_->y_max()}) {
      if (inside(p)) splits_.push_back(p);
    }
    std::sort(splits_.begin(), splits_.end(), [d](double a, double b) { return d * a < d * b; });
    splits_.push_back(y);
    double p = from;
    for (double q : splits_) {
      // A point inside (p, q) puts the memory on the branch of the whole open piece.
      const double m = p + 0.5 * (q - p);
      if (m != p && m != q) {
        add(hce_->drive(m));
        piece(p, q);
      }
      add(hce_->drive(q));
      p = q;
    }
  }

  Extent ext;

 private:
  void add(double x) {
    ++*work_;
    ext.add(x);
  }
  // The drive's range over the piece [p, q] of the current branch.
  void piece(double p, double q) {
    const HceAxis::BranchMap b = hce_->branch_map();
    double s0 = std::clamp(b.s_off + b.s_gain * p, -1.0, 1.0);
    double s1 = std::clamp(b.s_off + b.s_gain * q, -1.0, 1.0);
    if (s0 > s1) std::swap(s0, s1);
    double lo, hi;
    branches_.range(s0, s1, b.dir, b.w, &lo, &hi);
    ext.add(b.x_off + b.kx * lo);
    ext.add(b.x_off + b.kx * hi);
  }

  HceAxis* hce_;
  LinearGain lin_;
  bool comp_;
  std::uint64_t* work_;
  BranchExtremes branches_;
  bool started_ = false;
  double last_ = 0.0;
  std::vector<double> splits_;
};

RangeCheck judge(const Snapshot& s, const Extent (&ext)[3], std::uint64_t work) {
  RangeCheck r;
  for (int c = 0; c < 3; ++c) {
    r.min_V[c] = ext[c].lo;
    r.max_V[c] = ext[c].hi;
    const ChannelLimits& l = s.settings.limits.channel[c];
    r.ok = r.ok && ext[c].lo >= l.min_V && ext[c].hi <= l.max_V;
  }
  r.work = work;
  return r;
}

// The correction holds the lower saturation drive, whether or not HCE is on; the plane's height
// at the start point.
void add_fixed(const Snapshot& s, const std::array<HceAxis, 2>& hce, double u0, double v0,
               Extent (&ext)[3]) {
  ext[0].add(hce[0].inverse().saturation_drive(-1.0));
  ext[1].add(hce[1].inverse().saturation_drive(-1.0));
  ext[2].add(s.settings.z_volts_per_nm * s.window.plane_at(u0, v0));
}

}  // namespace

RangeCheck frame_range(const Snapshot& s, AxisNm off) {
  const Trajectory& t = s.trajectory;
  std::array<HceAxis, 2> hce = s.hce;
  hce[0].reset(-1.0);
  hce[1].reset(-1.0);
  const bool comp = s.settings.hce_enabled;
  const double gain = s.settings.z_volts_per_nm;
  std::uint64_t work = 0;
  AxisSweep axis[2] = {{&hce[0], s.linear[0], comp, &work}, {&hce[1], s.linear[1], comp, &work}};
  Extent ext[3];

  // The approach, as frame_range_render() samples it: from its first sample on, monotone.
  double u0 = 0, v0 = 0;
  t.start_point(&u0, &v0);
  const AxisNm start = s.window.at(u0, v0);
  const double sat[2] = {hce[0].y_min(), hce[1].y_min()};
  const double end[2] = {start.x + off.x, start.y + off.y};
  for (int c = 0; c < 2; ++c) {
    axis[c].to(sat[c] + (1.0 / kApproachSamples) * (end[c] - sat[c]));
    axis[c].to(sat[c] + 1.0 * (end[c] - sat[c]));
  }
  add_fixed(s, hce, u0, v0, ext);

  // The forms of the targets and the plane (the window map is affine).
  const AxisNm o = s.window.at(0, 0), eu = s.window.at(1, 0), ev = s.window.at(0, 1);
  const double p0 = s.window.plane_at(0, 0);
  const LinearForm forms[3] = {{eu.x - o.x, ev.x - o.x},
                               {eu.y - o.y, ev.y - o.y},
                               {s.window.plane_at(1, 0) - p0, s.window.plane_at(0, 1) - p0}};
  std::uint64_t prev = ~0ull;  // the last key's sample, counted over both frames
  constexpr std::uint32_t kRun = 16;
  double u[kRun], v[kRun], x[kRun], y[kRun], z[kRun];
  RasterTag tag[kRun];
  for (std::uint64_t frame = 0; frame < 2; ++frame) {
    t.visit_key_samples(frame, forms, [&](const TrajectoryState& first, std::uint32_t count) {
      TrajectoryState st = first;
      std::uint64_t at = frame * t.frame_samples() + t.frame_offset(first);
      while (count > 0) {
        const std::uint32_t n = std::min(count, kRun);
        t.fill(st, {u, n}, {v, n}, {tag, n});
        work += n;
        s.window.map({u, n}, {v, n}, off, {x, n}, {y, n});
        plane_drive(s.window, gain, {u, n}, {v, n}, {z, n});
        for (std::uint32_t i = 0; i < n; ++i, ++at) {
          const bool adjacent = at == prev + 1;
          prev = at;
          axis[0].to(x[i], adjacent);
          axis[1].to(y[i], adjacent);
          ext[2].add(z[i]);
        }
        count -= n;
      }
    });
  }
  ext[0].add(axis[0].ext.lo);
  ext[0].add(axis[0].ext.hi);
  ext[1].add(axis[1].ext.lo);
  ext[1].add(axis[1].ext.hi);
  return judge(s, ext, work);
}

RangeCheck frame_range_render(const Snapshot& s, AxisNm off) {
  const Trajectory& t = s.trajectory;
  std::array<HceAxis, 2> hce = s.hce;
  hce[0].reset(-1.0);
  hce[1].reset(-1.0);
  const bool comp = s.settings.hce_enabled;
  const double gain = s.settings.z_volts_per_nm;
  Extent ext[3];
  std::uint64_t work = 0;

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
  work += na;
  ext[0].add({dx, na});
  ext[1].add({dy, na});
  add_fixed(s, hce, u0, v0, ext);

  TrajectoryState st{};
  const std::uint64_t total = 2 * t.frame_samples();
  std::uint64_t done = 0;
  while (done < total) {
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
  work += done;
  return judge(s, ext, work);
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
                            volts(r.max_V[c] - l.max_V) + " V above " + lim + ".max_V",
                        ErrorKind::kRange};
    }
    if (r.min_V[c] < l.min_V) {
      return ParamError{"frame", volts(r.min_V[c]) + " V", allowed,
                        std::string(kUpper[c]) + " drive reaches " + volts(r.min_V[c]) + " V, " +
                            volts(l.min_V - r.min_V[c]) + " V below " + lim + ".min_V",
                        ErrorKind::kRange};
    }
  }
  return r;
}

}  // namespace spmscan::engine
