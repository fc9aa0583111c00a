// engine.hpp: the real-time engine — one RT thread rendering trajectory → window → HCE → limits →
// driver.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/driver.hpp"
#include "engine/frame_range.hpp"
#include "engine/output_page.hpp"
#include "engine/play.hpp"
#include "engine/settings.hpp"
#include "engine/status.hpp"
#include "engine/types.hpp"
#include "model/result.hpp"
#include "rt/latency_histogram.hpp"

namespace spmscan::engine {

/// What the start-up probe found: whether SCHED_FIFO and mlockall are in force, and if not, the
/// true reason (the errno text and what to change, e.g. "LimitRTPRIO").
struct RtReport {
  bool sched_fifo = false;
  bool memory_locked = false;
  std::string sched_reason;   ///< empty when granted
  std::string memory_reason;  ///< empty when granted
};

/// The engine. All public methods are called from non-RT threads (the API thread); they never
/// wait for the RT thread. A rejected call changes nothing.
class Engine {
 public:
  /// Configures the driver (already configured by the caller) into an engine with the given
  /// setup and initial settings; validates both (errors name the field).
  /// `hard` are the config's limits, which Settings::limits may only narrow.
  static Result<std::unique_ptr<Engine>> make(const EngineSetup& setup, Driver& driver,
                                              const DriverInfo& info, const Settings& initial,
                                              const Limits& hard);
  /// make() with the initial settings' limits as the hard ones.
  static Result<std::unique_ptr<Engine>> make(const EngineSetup& setup, Driver& driver,
                                              const DriverInfo& info, const Settings& initial);
  ~Engine();  ///< stops the RT thread (after park) if running

  /// The hook for outputs that are not at park when the engine starts: the previous run's last
  /// outputs from its output page, and later a hardware driver's read-back of its DAC (a driver
  /// that can read back its outputs overrides the page). Before start() only. The engine starts
  /// from these outputs and ramps them to park at the slew limit — never a jump; the driver is
  /// told them (Driver::assume_outputs). Values beyond the hard limits are clamped, and each
  /// clamp is named in the returned notes; NaN or infinite values are refused (nothing changes).
  Result<std::vector<std::string>> set_initial_outputs(const std::array<double, 3>& volts,
                                                       bool amplifier_enable);
  /// The outputs set_initial_outputs() took (after clamping); none when the engine started at park.
  const std::optional<std::array<double, 3>>& initial_outputs() const;
  /// The output page (setup.output_page_path): what it held before, and why it cannot be
  /// written (error()) when it cannot; !mapped() and no error when none was asked for.
  const OutputPage& output_page() const;

  /// Probes and starts the RT thread: activates the driver, prefaults the stack, asks for
  /// SCHED_FIFO and mlockall. Fails only when the driver or thread cannot start.
  Result<RtReport> start();
  /// Ramps every output to park within the slew limit, stops the thread and deactivates the
  /// driver; returns when done or after timeout_s (offline: timeout_s of simulated periods).
  void shutdown(double timeout_s = 5.0);

  /// Offline mode, for tests and offline rendering: activates the driver but starts no thread;
  /// the caller's thread runs the RT periods with step() on a simulated clock that starts at
  /// clock_ns and advances one period per period run. The RT thread's period function is the
  /// same one; every other method behaves as with start(). A driver that emulates its FIFO
  /// from time must read clock_ns() (the software drivers read CLOCK_MONOTONIC, so offline
  /// they would look dry or full: use a driver on the simulated clock).
  Result<RtReport> start_offline(std::int64_t clock_ns = 1'000'000'000);
  /// Offline only: runs `periods` RT periods, each at its deadline (or later after stall()).
  void step(std::size_t periods = 1);
  /// Offline only: advances the simulated clock by `seconds` without running a period, as if
  /// the RT thread had been starved that long (the next step() counts the overruns).
  void stall(double seconds);
  /// The engine's clock in ns: CLOCK_MONOTONIC, or the simulated one offline.
  std::int64_t clock_ns() const;

  /// Validates settings and publishes them as the next snapshot. Refused (changing nothing):
  /// invalid fields; a frame whose compensated drive leaves the voltage limits (saying by how
  /// much); a change of the loop parameters while scanning (HCE on/off is cross-faded).
  Result<std::uint64_t> apply(const Settings& s);
  /// apply() with new hard limits (config reload): both change together or neither does.
  Result<std::uint64_t> apply(const Settings& s, const Limits& hard);
  /// The hard limits in force.
  const Limits& hard_limits() const;
  /// A copy of the settings last accepted by apply(); safe from any non-RT thread while another
  /// one applies (a copy, under a lock held only for the copy, never during apply's check).
  Settings settings() const;
  /// The drive range a settings' frame needs (the check apply() makes).
  RangeCheck check_range(const Settings& s) const;

  Result<bool> scan_start();   ///< compulsory correction, approach, then frames; refused in fault
  Result<bool> scan_stop();    ///< finish nothing: ramp to park
  Result<bool> scan_pause();   ///< hold at the current point, keep the history
  Result<bool> scan_resume();  ///< continue from the held point
  Result<bool> move_to(const MoveRequest& m);  ///< vector move; refused while scanning
  /// Plays a precomputed X/Y drive (the calibration run, engine/play.hpp) and captures the
  /// sensor per sample. Refused (nothing changes) unless idle without a fault, without a position
  /// sensor, or for a drive that is empty, of unequal lengths, not finite, beyond the limits in
  /// force, or with a step beyond the slew limit (the error names "play.x_V[k]" with the value
  /// and the range). The RT thread ramps from park to the first sample at the slew limit
  /// (State::kCalibrating), plays every sample, waits for the input latency, then ramps to park.
  /// scan_stop() ends it (kStopped); a fault ends it (kFault), also one that latched before the
  /// RT thread took it. The HCE memory is invalid after it; the creep feed-forward follows the
  /// played drive (through the linear gain, as in parking), so it knows that history. Progress:
  /// Status::play_played/play_total/play_captured/play_outcome.
  Result<bool> play_start(std::shared_ptr<PlayBuffer> play);
  void emergency_stop();       ///< latch kEmergencyStop: ramp to park, enable off
  Result<bool> fault_reset();  ///< clear a latched fault once parked; memory is rebuilt at start

  /// The latest status (seqlock copy; never blocks the RT thread).
  Status status() const;
  /// The RT thread's wake-up latency since start, in 1 µs bins (a copy; never blocks it).
  rt::LatencyCounts wake_latency() const;
  /// True while the RT thread's heartbeat advanced within setup.heartbeat_timeout_s.
  bool alive() const;
  /// True once the first RT period completed with the driver active (READY=1).
  bool ready() const;
  const RtReport& rt_report() const;      ///< what start() found
  const DriverInfo& driver_info() const;  ///< the driver's declaration
  std::string driver_error() const;       ///< the driver's last_error() (why kDriverError)
  const EngineSetup& setup() const;       ///< the fixed setup

  using Event = engine::Event;  ///< one RT event for the API thread's log (engine/types.hpp)
  /// An event from the RT thread (fault latched, frame completed, state changed), drained by
  /// the API thread for logging; false when none is pending.
  bool poll_event(Event* e);

 private:
  Engine();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spmscan::engine
