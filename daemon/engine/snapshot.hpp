// snapshot.hpp: a whole validated Settings — the immutable value the RT thread renders from.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "engine/limits_check.hpp"
#include "engine/settings.hpp"
#include "hce/axis.hpp"
#include "hce/correction.hpp"
#include "hce/creep.hpp"
#include "model/result.hpp"
#include "scan/drift.hpp"
#include "scan/thermal.hpp"
#include "scan/trajectory.hpp"
#include "scan/window.hpp"

namespace spmscan::engine {

/// The uncompensated drive of one axis, x = x0 + (y − y0)·bx/by: the straight line through
/// the loop's saturation points that HCE off falls back to.
struct LinearGain {
  double x0 = 0.0;        ///< drive at the loop's y shift
  double y0 = 0.0;        ///< the loop's y shift
  double v_per_nm = 1.0;  ///< bx/by
};

/// Settings after validation, with every lib object built. Copied only in the API thread
/// (UserDrift holds a table); the RT thread reads it in place and copies out the parts it
/// keeps state in (trajectory, window, HCE axes), which hold no heap memory.
struct Snapshot {
  Settings settings;                   ///< what was accepted (trajectory rate = the engine's)
  Trajectory trajectory;               ///< the validated scan trajectory
  Window window;                       ///< the validated window
  std::array<HceAxis, 2> hce;          ///< X, Y compensators, memory at the lower saturation point
  std::array<LinearGain, 2> linear{};  ///< X, Y drive with HCE off
  UserDrift drift;                     ///< the user's drift
  DriftLimiter drift_limiter;          ///< keeps the window inside the compensable range
  CompulsoryCorrection correction;     ///< the correction (at the engine's sample rate)
  std::array<std::optional<CreepModel>, 2> creep{};  ///< X, Y creep feed-forward (at rest at 0)
  std::optional<ThermalModel> thermal;  ///< the self-heating estimate; nullopt when it is off
  std::uint32_t crossfade_samples = 1;  ///< samples of the HCE on/off cross-fade: one line
  std::uint64_t version = 0;            ///< 1 for the initial settings, +1 per accepted apply
  std::uint64_t drift_generation = 0;   ///< +1 whenever the drift settings change (clock restarts)
  std::uint64_t loops_generation = 0;   ///< +1 whenever the loops or HCE options change
};

/// True when a and b have the same compensator (loops, family loops, HCE options and creep of
/// both axes): two Settings, or Settings and a config profile (anything with `loops`, `families`,
/// `hce` and `creep`).
template <class A, class B>
bool same_model(const A& a, const B& b) {
  return a.loops == b.loops && a.families == b.families && a.hce == b.hce && a.creep == b.creep;
}
/// True when two thermal configurations are the same (ThermalConfig has no operator==).
bool same_thermal(const ThermalConfig& a, const ThermalConfig& b);
/// True when two trajectory configurations describe the same scan.
bool same_trajectory(const TrajectoryConfig& a, const TrajectoryConfig& b);
/// True when two user drift configurations are the same.
bool same_drift(const UserDriftConfig& a, const UserDriftConfig& b);

/// Validates every field of s and builds the snapshot (version and generations left 0); the
/// error names the field by its settings path ("trajectory.frame.lines", "window.size_x_nm",
/// "model.loops[1].bx", "drift.table[2].t_s", "limits.y.slew_V_per_s", "correction.settle_s").
/// When `previous` (an accepted snapshot) has the same model (same_model), its compensators
/// are reused instead of built again: a frame, window or drift change never rebuilds the HCE.
/// The range check (drive voltages over a frame) is separate: check_frame_range().
Result<Snapshot> make_snapshot(const Settings& s, const EngineSetup& setup, const Limits& hard,
                               const Snapshot* previous = nullptr);

}  // namespace spmscan::engine
