// renderer.hpp: the RT thread's state machine — one block per period from the snapshot in use,
// with every buffer preallocated; no clock, thread or driver, so it also runs offline.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "drivers/driver.hpp"
#include "engine/creep_stage.hpp"
#include "engine/play_stage.hpp"
#include "engine/sensor_drift.hpp"
#include "engine/snapshot.hpp"
#include "engine/status.hpp"
#include "engine/thermal_stage.hpp"
#include "engine/types.hpp"
#include "hce/axis.hpp"
#include "hce/branch_table.hpp"
#include "hce/correction.hpp"
#include "scan/point_move.hpp"
#include "scan/trajectory.hpp"
#include "scan/window.hpp"

namespace spmscan::engine {

/// Renders blocks. Constructed (allocating its buffers) outside the RT thread; afterwards every
/// member is allocation-free, lock-free and non-throwing. Of the Status record it writes every
/// field but the period loop's (heartbeat, overruns, commands_*, sched_fifo, memory_locked,
/// wake latency, the driver stage's time, true position): its counters where they count, the
/// rest in one place (publish_status) from its own state.
class Renderer {
 public:
  /// Buffers for blocks of up to `capacity` samples; `initial` stays in use until use().
  Renderer(const EngineSetup& setup, const Snapshot& initial, std::size_t capacity);

  /// Before the first render(): the outputs are at `volts` (already within the hard limits), not
  /// at park — the previous run's last outputs, or a driver's read-back. The renderer ramps
  /// them to park at the slew limit, never jumps: kParking with the amplifier kept on when it
  /// was on, else idle with it off. Outputs at park change nothing.
  void start_from(const std::array<double, 3>& volts, bool amplifier_enable);
  /// The snapshot to render from from now on; it must stay valid until the next use().
  void use(const Snapshot& s);
  /// Carries out a command; false when the state refuses it (nothing changes).
  bool command(const Command& c);
  /// Latches a fault (the first one is kept): enable off, ramp to park, memory invalid.
  void fault(Fault f);
  /// The driver's answer to the last block: device errors latch, a full queue latches once it
  /// stayed full for `queue_full_limit` blocks in a row. A block the driver did not output
  /// (anything but kOk and kUnderrun) leaves the output where the last one did: the slew stage
  /// goes on from there, so the next block cannot jump.
  void driver_result(DriverCode c, int queue_full_limit);
  /// The output lacked `samples` (an underrun): a scan skips them so that it stays in time with
  /// the output clock (the slew stage keeps the drive from jumping); `fault_samples` or more
  /// while the outputs move latch kUnderrun.
  void output_lost(std::uint64_t samples, std::uint64_t fault_samples);

  /// The driver's input latency (DriverInfo::input_latency_samples): how long a play waits
  /// beyond the samples in flight for its last sensor rows. Before the first render().
  void set_input_latency(std::uint32_t samples) { input_latency_ = samples; }
  /// The driver has a position sensor: the drift estimate between frames is on (when enabled)
  /// from the start. Before the first render().
  void attach_sensor() { sensor_drift_.attach_sensor(); }
  /// The input rows the driver delivered this period (DriverIo::poll), with the position
  /// sensor's input indices sensor_x/y: a play stores the sensor values of its samples, and the
  /// drift estimate between frames sums those of each frame's first line.
  void sensor_rows(std::span<const std::uint64_t> tags, std::span<const double> values,
                   std::size_t inputs, int sensor_x, int sensor_y) noexcept {
    play_.capture(tags, values, inputs, sensor_x, sensor_y);
    sensor_drift_.sensor_rows(tags, values, inputs, sensor_x, sensor_y);
  }

  /// Renders up to `n` samples (at most the capacity) and points `block` at them.
  std::size_t render(std::size_t n, OutputBlock* block);

  State state() const { return state_; }  ///< the current state
  Status& status() { return status_; }    ///< the status record (the period loop adds its fields)
  /// Events since the last clear_events().
  std::span<const Event> events() const { return {events_.data(), n_events_}; }
  void clear_events() { n_events_ = 0; }         ///< drop the events (after handing them on)
  std::size_t capacity() const { return cap_; }  ///< largest block

 private:
  bool drives() const;   // the outputs follow targets (approach, scanning, moving)
  bool at_park() const;  // every output at its park value
  void set_state(State s);
  void event(Event::Kind k);
  void start_correction();
  void start_approach();
  void frame_end(std::uint64_t next_sample);
  bool start_move();
  void update_limits(double dt);
  void update_window(double dt);
  void drive_xy(std::size_t n, double* hce_clamps);
  const double* creep_inverse(int axis, std::size_t n);
  void follow_creep(State rendering, std::size_t n);
  void fill_const(std::span<double> v, double x);
  void hold(std::size_t n, const std::array<double, 3>& volts);
  std::size_t render_state(State rendering, std::size_t n, double* hce_clamps);
  void end_state(State rendering);
  std::uint32_t limit_outputs(std::size_t n);
  void fill_block(std::size_t n, OutputBlock* block) const;
  void publish_status();
  std::size_t render_scan(std::size_t n);
  void render_correction(std::size_t n);
  void render_approach(std::size_t n);
  void render_move(std::size_t n);
  void render_play(std::size_t n);
  bool start_play(PlayBuffer* p);
  AxisNm sample_of_target(AxisNm t) const;
  std::uint64_t stamp() const;  // the clock for stage timing, 0 when it is off
  void stage(std::uint32_t StageTimes::*field, std::uint64_t t0, std::uint64_t t1);

  EngineSetup setup_;
  double fs_;
  const Snapshot* snap_;
  std::size_t cap_;
  std::vector<double> u_, v_, tx_, ty_, cx_, cy_, lx_, ly_, px_, py_, hx_, hy_;
  std::array<std::vector<double>, 3> volts_;
  std::vector<RasterTag> tags_;

  State state_ = State::kIdle;
  Fault fault_ = Fault::kNone;
  bool memory_valid_ = false;
  bool resumable_ = false;  // paused within a scan (not after a move)
  bool move_pending_ = false;
  bool frame_ended_ = false;  // the last scan block ended a frame
  MoveRequest move_req_{};
  std::optional<PointMove> move_;
  PlayStage play_;  // the drive of State::kCalibrating
  std::uint32_t input_latency_ = 0;
  std::uint64_t move_index_ = 0;

  std::array<HceAxis, 2> hce_;       // RT copies (HceAxis::copy_rt) of the snapshot's axes…
  std::vector<BranchTable> tables_;  // …viewing these tables when tabulated
  std::array<CompulsoryCorrection, 2> corr_;
  ThermalStage thermal_;                // self-heating from the drive → DriftComponents::thermal
  ThermalConfig thermal_cfg_{};         // the configuration thermal_ was taken with
  SensorDriftStage sensor_drift_;       // drift seen by the sensor → DriftComponents::sensor
  AxisNm drift_user_{};                 // the user component of the last update_window
  std::array<const double*, 2> hin_{};  // the HCE's input of the last drive block, per axis
  std::array<CreepStage, 2> creep_;     // X, Y creep feed-forward, stepped every sample
  std::array<double, 2> corr_x0_{}, corr_xsat_{}, corr_h0_{};  // correction: drive from, to; h from
  Trajectory traj_;
  TrajectoryState tstate_{};
  double approach_f_ = 0, approach_step_ = 0;
  AxisNm approach_from_{};

  WindowConfig wcfg_{};
  Window win_, win_prev_;
  bool win_moving_ = false;
  AxisNm off_{}, off_prev_{};
  std::uint64_t drift_generation_ = 0, drift_epoch_ = 0;

  std::array<double, 3> out_{}, lo_{}, hi_{};
  std::array<double, 3> out_before_{};  // out_ before the last block (the driver's output)
  bool enable_ = false;                 // amplifier enable of the last block (or of start_from)
  double blend_ = 1.0;
  AxisNm target_{};
  int queue_full_run_ = 0;
  std::uint64_t sample_ = 0;

  Status status_{};
  std::array<Event, 16> events_{};
  std::size_t n_events_ = 0;
};

}  // namespace spmscan::engine
