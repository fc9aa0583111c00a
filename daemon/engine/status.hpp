// status.hpp: the engine's status record — trivially copyable, published by the RT thread.
#pragma once

#include <array>
#include <cstdint>

#include "drivers/driver.hpp"
#include "engine/play.hpp"
#include "scan/drift.hpp"

namespace spmscan::engine {

/// What the engine is doing.
enum class State : std::uint8_t {
  kIdle,         ///< outputs at park, amplifier enable off
  kCorrecting,   ///< compulsory correction: to the saturation point, hold, memory reset
  kApproach,     ///< from the saturation point to the frame's first sample, along its branch
  kScanning,     ///< rendering frames
  kPaused,       ///< holding the last point, history kept
  kMoving,       ///< move.to in progress (or settling)
  kParking,      ///< ramping to park (stop, shutdown)
  kCalibrating,  ///< playing a precomputed drive (Engine::play_start), the sensor captured
  kFault,        ///< latched fault: ramping to park, then parked until fault.reset
};
const char* state_name(State s);  ///< "idle", "correcting", …

/// Why a fault latched (fixed texts via fault_text()).
enum class Fault : std::uint8_t {
  kNone,
  kEmergencyStop,    ///< emergency_stop was called
  kDriverError,      ///< the driver reported kDeviceError
  kDriverQueueFull,  ///< the driver's I/O queue stayed full
  kUnderrun,         ///< the output ran dry (the lead was lost)
  kLimit,            ///< a drive would have left the voltage limits (clamped, then latched)
  kHceRange,         ///< a target left the compensable range of the loop
  kDriverFault,      ///< the driver reported a fault event (Status::driver_fault says which)
};
const char* fault_text(Fault f);  ///< "emergency stop", "driver error", …

/// Time per pipeline stage, the last period and the maximum since start, ns (all 0 unless
/// EngineSetup::stage_timing).
struct StageTimes {
  std::uint32_t trajectory_ns = 0, window_ns = 0, hce_ns = 0, limits_ns = 0, driver_ns = 0;
};

/// A complete status record (copied out through a seqlock). One writer per field: the period
/// loop (engine.cpp) writes heartbeat, overruns, sched_fifo, memory_locked, wake_latency_max_us,
/// the stage times' driver_ns, the true position, commands_done and commands_refused; the
/// renderer writes every other field.
struct Status {
  std::uint64_t heartbeat = 0;         ///< RT periods completed
  std::uint64_t samples = 0;           ///< samples rendered
  std::uint64_t overruns = 0;          ///< periods missed (skipped, never bursted)
  std::uint64_t underrun_samples = 0;  ///< samples the output lacked
  std::uint64_t settings_version = 0;  ///< version of the snapshot in use
  State state = State::kIdle;
  Fault fault = Fault::kNone;
  bool sched_fifo = false;                ///< the RT thread runs SCHED_FIFO
  bool memory_locked = false;             ///< mlockall is in force
  bool amplifier_enable = false;          ///< the enable output
  bool hce_enabled = true;                ///< compensation in use (after the cross-fade)
  float hce_blend = 1.0f;                 ///< cross-fade weight of the compensated drive, 0 … 1
  std::uint32_t wake_latency_max_us = 0;  ///< (the histogram: Engine::wake_latency())
  StageTimes stage_last{}, stage_max{};
  std::array<double, 3> output_V{};         ///< last X, Y, Z drive
  double target_x_nm = 0, target_y_nm = 0;  ///< last axis targets
  double true_x_nm = 0, true_y_nm = 0;      ///< driver's true position (sim) when it has one
  bool has_true_position = false;
  std::uint64_t frame = 0;                 ///< frames completed since scan.start
  std::uint32_t line = 0;                  ///< current line of the frame
  double frame_progress = 0;               ///< 0 … 1
  DriftStatus drift{};                     ///< drift components as applied
  std::uint64_t clamped_samples = 0;       ///< samples the limits stage clamped
  std::uint64_t slew_limited_samples = 0;  ///< samples the slew stage limited
  std::array<double, 2> creep_nm{};        ///< X, Y creep the feed-forward holds now (nm)
  std::uint64_t creep_held_samples = 0;    ///< samples whose creep correction met the range
  /// Compulsory corrections between frames (correction.max_error_nm), since start; there is no
  /// Z-retract or feedback-hold output: Z holds the plane value of the frame's start meanwhile.
  std::uint64_t frame_corrections = 0;
  std::uint64_t frame_correction_sample = 0;  ///< first sample of the last one
  double correction_estimate_nm = 0.0;  ///< open-loop error estimate at the last frame's end (nm)
  bool parked = true;                   ///< every output is at its park value
  bool memory_valid = false;            ///< the HCE memory is known (false after park or fault)
  bool resumable = false;               ///< paused within a scan (scan.resume continues it)
  std::uint64_t play_played = 0;        ///< samples of the last play output so far
  std::uint64_t play_total = 0;         ///< samples of the last play (0: none since start)
  std::uint64_t play_captured = 0;      ///< sensor rows of it captured
  PlayOutcome play_outcome = PlayOutcome::kPending;  ///< how it ended (pending: none yet)
  std::uint64_t commands_done = 0;     ///< commands the RT thread has taken (done or refused)
  std::uint64_t commands_refused = 0;  ///< of those, refused by the state they met
  // The driver beyond its outputs (engine/driver_io.cpp).
  DriverFaultKind driver_fault = DriverFaultKind::kNone;  ///< the first fault event's kind
  std::uint64_t driver_fault_sample = 0;                  ///< and its sample index
  ChannelMask unreachable_channels = 0;  ///< outputs the driver no longer reaches (bit c)
  bool has_position_sensor = false;      ///< sensor_x/y_nm hold the driver's sensor reading
  double sensor_x_nm = 0, sensor_y_nm = 0;
  std::uint8_t input_count = 0;             ///< the driver's input channels (DriverInfo)
  std::array<double, kMaxInputs> inputs{};  ///< the latest input row
  std::uint64_t input_sample = 0;           ///< its output sample index
  std::uint64_t input_rows = 0;             ///< input rows read since start
};

}  // namespace spmscan::engine
