// settings.hpp: what the API and the config may set on the engine — plain data, not yet validated.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "family/family.hpp"
#include "hce/axis.hpp"
#include "hce/correction.hpp"
#include "model/loop_params.hpp"
#include "scan/drift.hpp"
#include "scan/sensor_drift.hpp"
#include "scan/thermal.hpp"
#include "scan/trajectory.hpp"
#include "scan/window.hpp"

namespace spmscan::engine {

/// correction.max_error_nm's upper bound (nm); 0 is off.
inline constexpr double kMaxCorrectionErrorNm = 1e6;

/// Fixed for the life of the RT thread (config only; a change needs a restart).
struct EngineSetup {
  double sample_rate_hz = 100e3;         ///< output samples per second, 1e3 … 2e5
  double period_s = 1e-3;                ///< RT wake-up period, 1e-4 … 1e-2 s
  int lead_periods = 4;                  ///< periods of samples kept ahead in the driver, 1 … 64
  int rt_priority = 80;                  ///< SCHED_FIFO priority, 1 … 99 (0: do not ask for it)
  bool lock_memory = true;               ///< mlockall(MCL_CURRENT | MCL_FUTURE) when permitted
  int cpu = -1;                          ///< CPU to pin the RT thread to, −1 for none
  std::size_t stack_bytes = 256 * 1024;  ///< RT thread stack, prefaulted, 64 KiB … 8 MiB
  double heartbeat_timeout_s = 1.0;      ///< RT thread silent this long → watchdog stops (daemon)
  double underrun_fault_s = 0.1;  ///< output dry this long while it moves → kUnderrun, 1e-4 … 10 s
  /// Time each pipeline stage every period (status.get stage_times; two clock reads a stage).
  /// Off by default: the fixed per-block cost of the clock reads is a measurable share of a
  /// 1 ms block. Config engine.stage_timing.
  bool stage_timing = false;
  /// The persisted-output page (engine/output_page.hpp) the RT thread writes every period;
  /// empty for none. Set by the daemon (<state_dir>/outputs.page), not by the config.
  std::string output_page_path;

  // The bounds check_setup() applies (their one home; the config and its schema use them).
  static constexpr double kMinSampleRateHz = 1e3, kMaxSampleRateHz = 2e5;  ///< sample_rate_hz
  static constexpr double kMinPeriodS = 1e-4, kMaxPeriodS = 1e-2;          ///< period_s
  static constexpr int kMaxLeadPeriods = 64;                               ///< lead_periods ≥ 1
  static constexpr int kMaxRtPriority = 99;                                ///< rt_priority ≥ 0
  static constexpr int kMaxCpu = 1023;  ///< cpu ≥ −1 (CPU_SETSIZE − 1 on glibc)
  static constexpr std::size_t kMinStackBytes = 64 * 1024, kMaxStackBytes = 8 * 1024 * 1024;
  static constexpr double kMinHeartbeatS = 1e-2, kMaxHeartbeatS = 60.0;  ///< heartbeat_timeout_s
  static constexpr double kMinUnderrunFaultS = 1e-4, kMaxUnderrunFaultS = 10.0;
};

/// Per-channel output limits (amplifier input volts, config.voltage_reference says which).
struct ChannelLimits {
  double min_V = -300.0;      ///< lowest drive
  double max_V = 300.0;       ///< highest drive
  double slew_V_per_s = 1e5;  ///< largest |dV/dt| of the output, > 0
  double park_V = 0.0;        ///< rest value when idle, stopped and faulted
};

/// Limits: the config sets the hard ones; the API may only narrow them (limits.set).
struct Limits {
  std::array<ChannelLimits, 3> channel{};  ///< X, Y, Z
  double centre_slew_nm_s = 1e4;           ///< window centre and drift offset changes, nm/s
  double size_slew_nm_s = 1e4;             ///< window size changes, nm/s
  double rotation_slew_rad_s = 1.0;        ///< window rotation changes, rad/s
};

/// The law of an axis's creep feed-forward (docs/loop-schema.md "creep"). Only the logarithmic
/// law today; a bank of modes (τ_k, w_k) is the next member of this enum and of CreepSettings.
enum class CreepLaw : std::uint8_t {
  kLog,  ///< Δy·(1 + γ·log10(1 + t/t0)) after a step Δy (lib/hce/creep.hpp CreepParams)
};

/// One axis's creep feed-forward as the profile gives it; validated by CreepModel::make.
struct CreepSettings {
  CreepLaw law = CreepLaw::kLog;    ///< which law the members below parameterize
  double gamma_per_decade = 0.015;  ///< γ, relative growth per decade of time
  double t0_s = 0.1;                ///< t0, the time scale of the log law (s)
  double horizon_s = 3600.0;        ///< memory: beyond it creep saturates (s)

  friend bool operator==(const CreepSettings&, const CreepSettings&) = default;
};

/// Everything a client may tune: frame, mode, window, model, drift, limits. The API thread
/// validates a whole Settings into a Snapshot before the engine sees it.
struct Settings {
  TrajectoryConfig trajectory{};      ///< mode and frame (trajectory.frame.sample_rate_hz is
                                      ///< overwritten with EngineSetup::sample_rate_hz)
  WindowConfig window{};              ///< size, centre, rotation, calibration, plane
  std::array<LoopParams, 2> loops{};  ///< X and Y axis loop (volts → nm)
  /// Per axis, a loop of a family (docs/loop-schema.md) that the HCE inverts by its branch
  /// table instead of loops[i]; loops[i] then holds its linear equivalent (x0, y0 ± bx, by: the
  /// compensable range, and the gain driven with the HCE off).
  std::array<std::optional<FamilySpec>, 2> families{};
  std::array<HceOptions, 2> hce{};  ///< X and Y minor-loop law and split exponent p
  /// X and Y creep feed-forward, applied to the targets before the HCE; nullopt: off.
  std::array<std::optional<CreepSettings>, 2> creep{};
  bool hce_enabled = true;        ///< compensate (true) or drive the linear gain by/bx
  UserDriftConfig drift{};        ///< user drift: velocity and/or time table
  Limits limits{};                ///< output and slew limits
  CorrectionParams correction{};  ///< compulsory correction before each scan
                                  ///< (correction.sample_rate_hz = the engine's rate)
  /// correction.max_error_nm: a correction between frames when the estimated error of the open
  /// minor loops (correction_error_estimate) of either axis exceeds it at a frame's end; 0 = off.
  double correction_max_error_nm = 0.0;
  /// drift.sensor: the position sensor's drift estimate between frames (scan/sensor_drift.hpp).
  SensorDriftConfig drift_sensor{};
  /// The self-heating estimate (1995:28, 1995:46) fed from the engine's drive; off while
  /// joule_per_v_nm = 0 on both axes.
  ThermalConfig thermal{};
  double z_volts_per_nm = 1.0;  ///< Z drive per nm of the plane term (−1000 … 1000)
  static constexpr double kMaxZVoltsPerNm = 1e3;  ///< |z_volts_per_nm| at most
  std::string profile = "default";                ///< name of the model profile in use
};

}  // namespace spmscan::engine
