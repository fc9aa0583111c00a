// raster.hpp: the triangle raster frame (no idle stroke) in frame coordinates, block by block.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "model/result.hpp"

namespace spmscan {

/// Parameters of a raster frame. Frame coordinates: u (fast) and v (slow) span −1…1 over the
/// image; the overscan runs u beyond ±1. Every stroke of the fast axis is an image line (no idle
/// stroke, 1995 §III): forward lines (u rising) and backward lines (u falling) alternate, so a
/// frame of `lines` lines takes lines/2 fast-axis cycles. Row j lies at v = −1 + (2j+1)/lines.
struct RasterConfig {
  int pixels_per_line = 256;  ///< image pixels per line, 1 … 65536
  int lines = 256;  ///< image lines per frame (forward and backward alternate), 1 … 65536
  /// Fast-axis cycles per second — one forward plus one backward line, the SPM "scan rate"
  /// convention; 0 when the tip speed sets the timing.
  double line_rate_hz = 1.0;
  double tip_speed_nm_s = 0.0;    ///< forward tip speed (nm/s); 0 when line_rate_hz sets the timing
  double line_length_nm = 0.0;    ///< image line length (the window's fast size); tip speed only
  double sample_rate_hz = 100e3;  ///< output samples per second
  double backward_speed_ratio = 1.0;  ///< backward speed / forward speed (Nanonis' speed ratio)
  double overscan = 0.0;  ///< stroke beyond each end of the image line, a fraction of its length
  int return_lines = 2;   ///< strokes of the slow-axis return at the frame end, ≥ 1

  // The bounds check_frame_settings() applies (their one home; the schemas document them).
  static constexpr int kMaxCount = 65536;  ///< most pixels_per_line, lines, return_lines
  static constexpr double kMinBackwardSpeedRatio = 0.01;   ///< backward_speed_ratio, lowest
  static constexpr double kMaxBackwardSpeedRatio = 100.0;  ///< backward_speed_ratio, highest
  static constexpr double kMaxOverscan = 1.0;              ///< overscan, highest (lowest 0)
  static constexpr double kMaxLineRateHz = 1e6;            ///< line_rate_hz, highest
  static constexpr double kMaxTipSpeedNmS = 1e12;          ///< tip_speed_nm_s, highest

  friend bool operator==(const RasterConfig&, const RasterConfig&) = default;
};

/// The realized timing: sample counts are integers, so rates differ slightly from the request.
struct RasterTiming {
  std::uint32_t forward_samples = 0;         ///< samples per forward line, overscan included
  std::uint32_t backward_samples = 0;        ///< samples per backward line, overscan included
  std::uint32_t forward_image_samples = 0;   ///< samples of a forward line inside the image
  std::uint32_t backward_image_samples = 0;  ///< samples of a backward line inside the image
  std::uint32_t strokes_per_frame = 0;       ///< lines + return_lines
  std::uint64_t frame_samples = 0;           ///< samples per frame, the return included
  double stroke_extent = 1.0;  ///< u_e = 1 + 2·overscan: the fast axis runs over [−u_e, u_e]
  double line_rate_hz = 0.0;   ///< fast-axis cycles per second (the fast axis' loop rate)
  double frame_rate_hz = 0.0;  ///< frames per second (the slow axis' loop rate)
};

/// Bits of RasterTag::flags.
struct RasterFlag {
  static constexpr std::uint16_t kForward = 1u << 0;     ///< u rising (clear: backward, u falling)
  static constexpr std::uint16_t kImage = 1u << 1;       ///< inside the image (clear: overscan)
  static constexpr std::uint16_t kLineStart = 1u << 2;   ///< first sample of a stroke (turn point)
  static constexpr std::uint16_t kFrameStart = 1u << 3;  ///< first sample of a frame
  static constexpr std::uint16_t kFrameEnd = 1u << 4;    ///< last image sample of a frame
  static constexpr std::uint16_t kReturn = 1u << 5;      ///< a stroke of the slow-axis return
};

/// What a sample is, besides its position.
struct RasterTag {
  /// Stroke in the frame: image line (row) 0 … lines−1, then lines + i for return stroke i.
  std::uint32_t line = 0;
  /// Image column, 0 at u = −1, in both directions: a backward line visits N−1 … 0, so its
  /// recorded order is column N−1−pixel. kNoPixel outside the image.
  std::uint32_t pixel = 0;
  std::uint16_t flags = 0;  ///< RasterFlag bits
};

/// Marks RasterTag::pixel of a sample outside the image.
inline constexpr std::uint32_t kNoPixel = 0xFFFFFFFFu;

/// Where a generator stands; plain data, so that a scan resumes across blocks (and snapshots).
struct RasterState {
  std::uint64_t frame = 0;   ///< frames completed
  std::uint32_t stroke = 0;  ///< stroke within the frame (RasterTag::line)
  std::uint32_t sample = 0;  ///< sample within the stroke

  friend bool operator==(const RasterState&, const RasterState&) = default;
};

/// A validated raster. Each sample is a closed-form function of (stroke, sample), so any split
/// into blocks gives the same output bit for bit. The slow axis is a staircase: v is constant on
/// the image part of a line and moves only while the tip is in the overscan, linearly in the
/// fast-axis path from one row to the next across the turn (a step at the turn when overscan is
/// 0). The return runs the fast axis on in its triangle while v ramps back to the first row.
class Raster {
 public:
  /// Validates a configuration and derives the timing; the error names the offending field.
  static Result<Raster> make(const RasterConfig& c);

  /// Fills min(u.size(), v.size(), tag.size()) samples from `s` on, advancing `s`; returns the
  /// count. No allocation. A state this raster cannot have reached (one kept across a
  /// reconfiguration) restarts at the next frame.
  std::size_t fill(RasterState& s, std::span<double> u, std::span<double> v,
                   std::span<RasterTag> tag) const;

  const RasterConfig& config() const { return cfg_; }     ///< the validated configuration
  const RasterTiming& timing() const { return timing_; }  ///< the realized timing
  /// First image sample of a forward (true) or backward stroke.
  std::uint32_t image_begin(bool forward) const { return stroke_[forward ? 0 : 1].image_begin; }
  /// One past the last image sample of a forward (true) or backward stroke.
  std::uint32_t image_end(bool forward) const { return stroke_[forward ? 0 : 1].image_end; }

 private:
  struct Stroke {                                               // one direction's sampling
    std::uint32_t samples = 0, image_begin = 0, image_end = 0;  // image is [begin, end)
    double step = 0.0;                                          // Δw per sample
  };
  Raster() = default;
  double row_v(std::uint32_t row) const;

  RasterConfig cfg_{};
  RasterTiming timing_{};
  Stroke stroke_[2]{};        // [0] forward, [1] backward
  double ue_ = 1.0;           // stroke extent u_e
  double turn_ = 0.0;         // fast-axis path of a turn, image end to the next image start
  double return_path_ = 0.0;  // path of the return, last image end to the first image start
  double half_pixels_ = 0.0;  // N/2: pixels per frame unit
};

}  // namespace spmscan
