// creep_stage.hpp: one axis's creep feed-forward in the RT path — target → creep inverse → HCE.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "engine/settings.hpp"
#include "hce/creep.hpp"

namespace spmscan::engine {

/// The creep model of one axis, stepped at every output sample in every state with the
/// hysteretic displacement h the axis is driven to (the HCE's input), so that its history —
/// the scan, the compulsory correction's move to saturation, the approach, a pause, a move,
/// parking — is the one the scanner lived. Allocation-free; off (no model) it passes targets
/// through and keeps only h.
class CreepStage {
 public:
  /// Takes the model of a new scan (at its compulsory correction). The same settings keep the
  /// model in use, state and all: the creep history is physical. Other settings replace it by
  /// `m` at rest at the present h (the new law cannot take the old one's mode states).
  void take(const std::optional<CreepModel>& m, const std::optional<CreepSettings>& settings);
  /// Puts the axis at rest at displacement h (no creep pending): the renderer's start.
  void rest_at(double h);

  /// Drive states: h[i] = target[i] − creep, the model advanced with it. An h that the creep
  /// correction alone would push out of [lo, hi] is held at the bound (counted); a target
  /// outside it passes unchanged, for the HCE's range fault. Returns the samples held.
  std::uint32_t compensate(std::span<const double> target, std::span<double> h, double lo,
                           double hi);
  /// Other states: advances the model by n samples along a straight line from the present h
  /// to h_end (reached at the last sample).
  void follow(double h_end, std::size_t n);

  bool on() const { return model_.has_value(); }  ///< a creep law is in use
  double h() const { return h_; }                 ///< the displacement of the last sample
  /// The creep offset the model holds now (nm; 0 when off).
  double creep() const { return model_ ? model_->creep() : 0.0; }

 private:
  std::optional<CreepModel> model_;
  std::optional<CreepSettings> settings_;
  double h_ = 0.0;
};

}  // namespace spmscan::engine
