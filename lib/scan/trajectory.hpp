// trajectory.hpp: every scan mode behind one type — frame coordinates and sample tags, block by
// block.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <utility>
#include <variant>

#include "model/result.hpp"
#include "scan/circle.hpp"
#include "scan/cycloid.hpp"
#include "scan/raster.hpp"
#include "scan/raster_idle.hpp"
#include "scan/raster_mode.hpp"
#include "scan/spiral.hpp"

namespace spmscan {

/// The scan modes of spmscand (`scan.mode.set`).
enum class ScanMode : std::uint8_t {
  kRaster,      ///< triangle raster, both directions are image lines (Raster)
  kRasterIdle,  ///< raster with an idle stroke: forward lines only, a separate faster retrace
  kCircle,      ///< circular scan (1995:44): u = cos ωt, v = sin ωt, one image line per turn
  kSpiral,      ///< Archimedean spiral from the centre out, at constant linear or angular speed
  kCycloid,     ///< cycloid: a circle whose centre advances along u, row by row
};

/// Stable lower-case name of a mode ("raster", "raster_idle", "circle", "spiral", "cycloid").
const char* scan_mode_name(ScanMode m);
/// The mode of a name, false when the name is unknown.
bool scan_mode_from_name(const char* name, ScanMode* out);

/// Mode-specific settings beside the common frame settings in RasterConfig (pixels per line,
/// lines, line rate or tip speed, sample rate, backward speed ratio, overscan). Frame
/// coordinates are the same for every mode: the image spans u, v ∈ [−1, 1].
struct TrajectoryConfig {
  ScanMode mode = ScanMode::kRaster;  ///< which generator
  RasterConfig frame{};               ///< common frame settings; lines, pixels, timing
  /// raster_idle: retrace speed / forward speed, ≥ 1 (the idle stroke is not imaged).
  double idle_speed_ratio = 4.0;
  /// spiral: true for constant linear (tip) speed, false for constant angular speed.
  bool spiral_constant_linear_speed = true;
  /// spiral: turns from the centre to the edge (the image radius 1); lines = turns.
  int spiral_turns = 32;
  /// cycloid: circle radius in frame units (0 < r ≤ 1); the centre advances along u by
  /// 2/pixels_per_line per turn and the rows step along v as in the raster.
  double cycloid_radius = 0.1;

  friend bool operator==(const TrajectoryConfig&, const TrajectoryConfig&) = default;
};

/// Where a generator stands; plain data so that a scan resumes across blocks.
using TrajectoryState = RasterState;

/// A linear form a·u + b·v of the frame coordinates: an axis target or the plane height less
/// its constant (the window map is affine).
struct LinearForm {
  double a = 0.0;  ///< coefficient of u
  double b = 0.0;  ///< coefficient of v
};

/// A validated trajectory of any mode. fill() is a closed-form function of the state, so any
/// split into blocks gives the same output bit for bit; it never allocates.
class Trajectory {
 public:
  /// Validates a configuration of any mode; the error names the offending field
  /// ("frame.lines", "cycloid_radius", …).
  static Result<Trajectory> make(const TrajectoryConfig& c);

  /// Fills min(u.size(), v.size(), tag.size()) samples from `s` on, advancing `s`; returns the
  /// count. Tags use RasterFlag bits (kImage, kForward, kLineStart, kFrameStart, kFrameEnd).
  std::size_t fill(TrajectoryState& s, std::span<double> u, std::span<double> v,
                   std::span<RasterTag> tag) const;

  /// Frame coordinates of the first sample of a frame (where a scan must start).
  void start_point(double* u, double* v) const;
  /// Samples per frame.
  std::uint64_t frame_samples() const;
  /// Largest |u| the trajectory reaches (overscan included) and largest |v|: bounds for
  /// Window::box and the voltage check.
  double u_extent() const;
  double v_extent() const;  ///< see u_extent()
  /// Samples of s's frame before s (0 for a state fill() would restart).
  std::uint64_t frame_offset(const TrajectoryState& s) const;
  /// Progress of state s through its frame, 0 … 1.
  double progress(const TrajectoryState& s) const;
  /// Bound of max(|Δu|, |Δv|) between consecutive samples, frame units, across line and frame
  /// boundaries too: the fastest the trajectory moves, per sample.
  double max_step() const;

  /// Visits, in frame order, samples of frame `frame` such that every form of `forms` is
  /// monotone over the samples between consecutive visited ones (so its turning samples are
  /// among them), as runs: visit(first, count) for `count` consecutive samples from `first`.
  /// The frame's first and last samples are visited. The work is O(strokes) for the rasters
  /// and the circle, O(turns) for the spiral and the cycloid (closed-form turning points, the
  /// samples each side of them), never O(samples).
  void visit_key_samples(
      std::uint64_t frame, std::span<const LinearForm> forms,
      const std::function<void(const TrajectoryState&, std::uint32_t)>& visit) const;

  const TrajectoryConfig& config() const { return cfg_; }  ///< the validated configuration

 private:
  using Generator = std::variant<RasterMode, RasterIdle, Circle, Spiral, Cycloid>;
  Trajectory(const TrajectoryConfig& c, Generator g) : cfg_(c), gen_(std::move(g)) {}
  TrajectoryConfig cfg_{};
  Generator gen_;  // the mode's generator, one alternative per ScanMode
};

}  // namespace spmscan
