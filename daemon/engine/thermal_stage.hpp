// thermal_stage.hpp: the self-heating estimate fed from the engine's own drive — the loss of
// the loops it traverses → ThermalModel → the thermal drift component.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "scan/raster.hpp"
#include "scan/thermal.hpp"
#include "scan/window.hpp"

namespace spmscan::engine {

/// Per axis the hysteresis loss of the last complete frame, ∮ x dh over it (drive V × the HCE's
/// input displacement nm, trapezoidal; a raster frame starts and ends at the same point, so the
/// path is closed): the areas of every line's loop and of the slow axis' frame loop. Times the
/// frame rate it is Σ area × cycle rate, the heating of (1995:28), held over the next frame;
/// outside a scan nothing heats. ThermalModel turns it into ΔT and the expansion (1995:46).
/// Allocation-free; off (no model) everything is 0.
class ThermalStage {
 public:
  /// The model to run from now on (at ambient); nullopt turns the estimate off.
  void take(const std::optional<ThermalModel>& m);
  /// A scan block: the drive x and displacement h of both axes and the raster tags. A frame
  /// starts at a kFrameStart tag: the loss of the frame before it becomes the heat.
  void scan_block(const std::array<std::span<const double>, 2>& x,
                  const std::array<std::span<const double>, 2>& h, std::span<const RasterTag> tags,
                  double frame_rate_hz);
  /// Not scanning: the loop is broken, nothing heats until the next complete frame.
  void idle();
  /// Advances the model by dt with the heat held.
  void step(double dt_s);

  bool on() const { return model_.has_value(); }  ///< a thermal model is in use
  /// The window offset that compensates the expansion: DriftComponents::thermal.
  AxisNm offset() const { return model_ ? model_->offset() : AxisNm{}; }
  /// The loss per frame of the last complete frame, per axis (V·nm).
  const std::array<double, 2>& frame_loss_v_nm() const { return loss_; }
  const std::optional<ThermalModel>& model() const { return model_; }  ///< the state, if on

 private:
  std::optional<ThermalModel> model_;
  std::array<double, 2> acc_{}, loss_{}, x_prev_{}, h_prev_{};
  double rate_hz_ = 0.0;
  bool started_ = false;  // a frame start has been seen since the last idle()
};

}  // namespace spmscan::engine
