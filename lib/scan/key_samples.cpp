// key_samples.cpp: the samples of a frame where a linear form of (u, v) can turn, per mode.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "scan/trajectory.hpp"

namespace spmscan {
namespace {

using Visit = std::function<void(const TrajectoryState&, std::uint32_t)>;
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * kPi;
// The sampled sequence turns at the floor or the ceiling of a critical point; the closed forms
// place it to far better than this fraction of a sample, so a neighbour is added only when it
// lies this close to a whole sample.
constexpr double kNearWhole = 1e-3;
// Cells per turn that start the root isolation of a circle's ramps.
constexpr double kRampCellsPerTurn = 64.0;

// The key samples of one stroke, collected, sorted and visited.
class StrokeKeys {
 public:
  StrokeKeys(std::uint64_t frame, const Visit& visit) : frame_(frame), visit_(visit) {}
  void begin(std::uint32_t stroke, std::uint32_t samples) {
    stroke_ = stroke;
    n_ = samples;
    keys_.clear();
    add(0);
    if (samples > 0) add(samples - 1);
  }
  void add(double k) {
    if (k >= 0.0 && k < n_) keys_.push_back(static_cast<std::uint32_t>(k));
  }
  // A critical point of the continuous form at fractional sample t.
  void around(double t) {
    if (!(t > -2.0 && t < n_ + 2.0)) return;
    const double f = std::floor(t), frac = t - f;
    add(f);
    add(f + 1.0);
    if (frac < kNearWhole) add(f - 1.0);
    if (frac > 1.0 - kNearWhole) add(f + 2.0);
  }
  // Visits the keys as runs of consecutive samples.
  void end() {
    std::sort(keys_.begin(), keys_.end());
    keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
    for (std::size_t i = 0; i < keys_.size();) {
      std::size_t j = i + 1;
      while (j < keys_.size() && keys_[j] == keys_[j - 1] + 1)
        ++j;
      visit_(TrajectoryState{frame_, stroke_, keys_[i]}, static_cast<std::uint32_t>(j - i));
      i = j;
    }
  }

 private:
  std::uint64_t frame_;
  const Visit& visit_;
  std::uint32_t stroke_ = 0, n_ = 0;
  std::vector<std::uint32_t> keys_;
};

// Amplitude and phase of a·cos θ + b·sin θ = R·cos(θ − ψ).
struct Harmonic {
  double r = 0.0, psi = 0.0;
  explicit Harmonic(const LinearForm& f) : r(std::hypot(f.a, f.b)), psi(std::atan2(f.b, f.a)) {}
};

// The raster's strokes are affine in the sample index between the image's ends.
void raster_stroke_breaks(const Raster& r, std::uint32_t stroke, StrokeKeys& keys) {
  const bool fwd = (stroke & 1u) == 0;
  for (std::uint32_t k : {r.image_begin(fwd), r.image_end(fwd)}) {
    keys.add(static_cast<double>(k) - 1.0);
    keys.add(k);
  }
}

void raster_keys(const RasterMode& m, std::uint64_t frame, const Visit& visit) {
  StrokeKeys keys(frame, visit);
  const Raster& r = m.raster();
  for (std::uint32_t s = 0; s < r.timing().strokes_per_frame; ++s) {
    keys.begin(s, m.stroke_samples(s));
    raster_stroke_breaks(r, s, keys);
    keys.end();
  }
}

void raster_idle_keys(const RasterIdle& m, int lines, std::uint64_t frame, const Visit& visit) {
  StrokeKeys keys(frame, visit);  // u and v are affine over each stroke
  for (std::uint32_t s = 0; s < 2u * static_cast<std::uint32_t>(lines); ++s) {
    keys.begin(s, (s & 1u) == 0 ? m.forward_samples() : m.retrace_samples());
    keys.end();
  }
}

// Critical points of L(t) = r(t)·R·cos(ω(m0 + t) − ψ) on a cosine ramp of r from r0 to r1 over
// S samples, isolated by bisection: a cell [t0, t1] whose ends have L' of one sign and
// |L'(t0)| + |L'(t1)| > M2·(t1 − t0), M2 ≥ |L''|, holds no root; the others are halved down to
// two samples and visited.
void ramp_roots(const Harmonic& h, double m0, double omega, double r0, double r1, double S,
                StrokeKeys& keys) {
  const double dr = r1 - r0, k = kPi / S;
  auto d1 = [&](double t) {
    const double phi = omega * (m0 + t) - h.psi;
    const double r = r0 + dr * 0.5 * (1.0 - std::cos(k * t));
    const double rp = dr * 0.5 * k * std::sin(k * t);
    return h.r * (rp * std::cos(phi) - r * omega * std::sin(phi));
  };
  const double m2 =
      h.r *
      (std::abs(dr) * 0.5 * k * k + std::abs(dr) * k * omega + std::max(r0, r1) * omega * omega) *
      (1.0 + 1e-9);
  auto iso = [&](auto&& self, double t0, double t1, double a, double b) -> void {
    if (a * b > 0.0 && std::abs(a) + std::abs(b) > m2 * (t1 - t0)) return;
    if (t1 - t0 <= 2.0) {
      for (double t = std::floor(t0); t <= t1 + 1.0; t += 1.0)
        keys.around(t);
      return;
    }
    const double tm = 0.5 * (t0 + t1), c = d1(tm);
    self(self, t0, tm, a, c);
    self(self, tm, t1, c, b);
  };
  const int cells =
      std::max(1, static_cast<int>(std::ceil(S * omega / kTwoPi * kRampCellsPerTurn)));
  double t0 = 0.0, a = d1(0.0);
  for (int i = 1; i <= cells; ++i) {
    const double t1 = S * i / cells, b = d1(t1);
    iso(iso, t0, t1, a, b);
    t0 = t1;
    a = b;
  }
}

void circle_keys(const Circle& c, int lines, std::uint64_t frame, std::span<const LinearForm> forms,
                 const Visit& visit) {
  StrokeKeys keys(frame, visit);
  const double turn = c.turn_samples(), omega = kTwoPi / turn;
  for (std::uint32_t s = 0; s < c.strokes(); ++s) {
    const std::uint32_t n = c.samples_of(s);
    keys.begin(s, n);
    const double m0 =
        static_cast<double>(c.frame_offset(TrajectoryState{frame, s, 0}) % c.turn_samples());
    const std::uint32_t circle = s / 2;
    const double r0 = static_cast<double>(lines - static_cast<int>(circle)) / lines;
    for (const LinearForm& f : forms) {
      const Harmonic h(f);
      if (h.r == 0.0) continue;
      if ((s & 1u) == 0) {  // a circle: extremes at θ = ψ and ψ + π
        for (double th : {h.psi, h.psi + kPi}) {
          double k = std::fmod(th / omega - m0, turn);
          if (k < 0.0) k += turn;
          keys.around(k);
          keys.around(k - turn);
          keys.around(k + turn);
        }
      } else {
        const double r1 = s + 1 == c.strokes() ? 1.0 : r0 - 1.0 / lines;
        ramp_roots(h, m0, omega, r0, r1, n, keys);
      }
    }
    keys.end();
  }
}

// θ > 0 with g(θ) = θ − atan(1/θ) = c (c > −π/2): g rises strictly, g' = 1 + 1/(1 + θ²), so
// the root lies in (max(c, 0), c + π/2); Newton kept inside that bracket, bisecting otherwise.
double spiral_root(double c) {
  double lo = std::max(c, 0.0), hi = c + 0.5 * kPi, th = 0.5 * (lo + hi);
  for (int i = 0; i < 100; ++i) {
    const double f = th - std::atan(1.0 / th) - c;
    if (f == 0.0) break;
    (f < 0.0 ? lo : hi) = th;
    double next = th - f / (1.0 + 1.0 / (1.0 + th * th));
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - th) <= 1e-15 * th) return next;
    th = next;
  }
  return th;
}

void spiral_keys(const Spiral& sp, std::uint64_t frame, std::span<const LinearForm> forms,
                 const Visit& visit) {
  StrokeKeys keys(frame, visit);
  keys.begin(0, sp.spiral_samples());
  const double theta_end = kTwoPi * sp.turns();
  for (const LinearForm& f : forms) {
    // L = a·θ·R·cos(θ − ψ) turns where tan(θ − ψ) = 1/θ: θ − atan(1/θ) = ψ + jπ.
    const Harmonic h(f);
    if (h.r == 0.0) continue;
    for (double j = std::ceil((-0.5 * kPi - h.psi) / kPi);; j += 1.0) {
      const double c = h.psi + j * kPi;
      if (!(c > -0.5 * kPi)) continue;
      if (c > theta_end) break;
      const double th = spiral_root(c);
      const double x = sp.constant_linear_speed() ? sp.arc_of_theta(th) : th;
      keys.around(x / sp.sample_step());
    }
  }
  keys.end();
  keys.begin(1, sp.return_samples());  // u falls monotonically, v = 0
  keys.end();
}

void cycloid_keys(const Cycloid& cy, std::uint64_t frame, std::span<const LinearForm> forms,
                  const Visit& visit) {
  StrokeKeys keys(frame, visit);
  const Raster& r = cy.raster();
  const double rho = cy.radius(), turns = cy.turns_per_stroke();
  for (std::uint32_t s = 0; s < r.timing().strokes_per_frame; ++s) {
    const bool fwd = (s & 1u) == 0;
    const std::uint32_t n = fwd ? r.timing().forward_samples : r.timing().backward_samples;
    keys.begin(s, n);
    raster_stroke_breaks(r, s, keys);
    const double c = kTwoPi * turns / n;  // φ = c·k
    const std::uint32_t ends[4] = {0, r.image_begin(fwd), r.image_end(fwd), n};
    for (int p = 0; p < 3; ++p) {
      const std::uint32_t p0 = ends[p], p1 = ends[p + 1] == 0 ? 0 : ends[p + 1] - 1;
      if (p1 <= p0) continue;
      // The centre is affine over [p0, p1]: L = A + B·k + ρ·R·cos(c·k − ψ).
      double u[2], v[2];
      RasterTag tag[2];
      for (int e = 0; e < 2; ++e) {
        RasterState st{frame, s, e == 0 ? p0 : p1};
        r.fill(st, {&u[e], 1}, {&v[e], 1}, {&tag[e], 1});
      }
      for (const LinearForm& f : forms) {
        const Harmonic h(f);
        if (h.r == 0.0) continue;
        const double slope = (f.a * (u[1] - u[0]) + f.b * (v[1] - v[0])) / (p1 - p0);
        const double q = slope / (rho * h.r * c);
        if (!(std::abs(q) < 1.0)) continue;  // monotone over the piece
        const double as = std::asin(q);
        for (double beta : {h.psi + as, h.psi + kPi - as}) {
          const double j0 = std::ceil((c * p0 - beta) / kTwoPi) - 1.0;
          const double j1 = std::floor((c * p1 - beta) / kTwoPi) + 1.0;
          for (double j = j0; j <= j1; j += 1.0)
            keys.around((beta + kTwoPi * j) / c);
        }
      }
    }
    keys.end();
  }
}

}  // namespace

void Trajectory::visit_key_samples(
    std::uint64_t frame, std::span<const LinearForm> forms,
    const std::function<void(const TrajectoryState&, std::uint32_t)>& visit) const {
  const int lines = cfg_.frame.lines;
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, RasterMode>) {
          raster_keys(m, frame, visit);
        } else if constexpr (std::is_same_v<M, RasterIdle>) {
          raster_idle_keys(m, lines, frame, visit);
        } else if constexpr (std::is_same_v<M, Circle>) {
          circle_keys(m, lines, frame, forms, visit);
        } else if constexpr (std::is_same_v<M, Spiral>) {
          spiral_keys(m, frame, forms, visit);
        } else {
          cycloid_keys(m, frame, forms, visit);
        }
      },
      gen_);
}

}  // namespace spmscan
