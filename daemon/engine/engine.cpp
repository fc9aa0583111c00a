// engine.cpp: the engine's API-thread side (validation, snapshots, commands) and its RT loop
// (clock, lead, overruns, driver, status).
#include "engine/engine.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <thread>

#include "engine/driver_io.hpp"
#include "engine/renderer.hpp"
#include "engine/rt_thread.hpp"
#include "engine/snapshot.hpp"
#include "model/param_check.hpp"
#include "rt/clock.hpp"
#include "rt/latency_histogram.hpp"
#include "rt/seqlock.hpp"
#include "rt/spsc_ring.hpp"
#include "rt/triple_buffer.hpp"
#include "scan/point_move.hpp"

namespace spmscan::engine {
namespace {

using check::bad;
using check::within;

constexpr std::size_t kCommandRing = 64;
constexpr std::size_t kEventRing = 1024;
constexpr std::size_t kCommandsPerPeriod = 16;

using rt::now_ns;

Result<bool> check_setup(const EngineSetup& s, const DriverInfo& info) {
  if (!within(s.sample_rate_hz, EngineSetup::kMinSampleRateHz, EngineSetup::kMaxSampleRateHz))
    return bad("sample_rate_hz", s.sample_rate_hz, "1000 … 200000 Hz");
  if (s.sample_rate_hz > info.max_update_rate_hz) {
    return bad("sample_rate_hz", s.sample_rate_hz,
               "≤ " + check::num(info.max_update_rate_hz) + " Hz (the " + info.name +
                   " driver's maximum update rate)");
  }
  if (!within(s.period_s, EngineSetup::kMinPeriodS, EngineSetup::kMaxPeriodS))
    return bad("period_s", s.period_s, "1e-4 … 1e-2 s");
  if (s.sample_rate_hz * s.period_s < 1.0) {
    return bad("period_s", s.period_s, "≥ 1/sample_rate_hz",
               "a period renders at least one sample");
  }
  if (s.lead_periods < 1 || s.lead_periods > EngineSetup::kMaxLeadPeriods)
    return ParamError{"lead_periods", std::to_string(s.lead_periods), "1 … 64", {}};
  if (s.rt_priority < 0 || s.rt_priority > EngineSetup::kMaxRtPriority)
    return ParamError{"rt_priority", std::to_string(s.rt_priority), "0 … 99 (0: SCHED_OTHER)", {}};
  if (s.cpu < -1 || s.cpu > EngineSetup::kMaxCpu || s.cpu >= CPU_SETSIZE)
    return ParamError{"cpu", std::to_string(s.cpu), "−1 (none) or a CPU number", {}};
  if (s.stack_bytes < EngineSetup::kMinStackBytes || s.stack_bytes > EngineSetup::kMaxStackBytes)
    return ParamError{"stack_bytes", std::to_string(s.stack_bytes), "65536 … 8388608", {}};
  if (!within(s.heartbeat_timeout_s, EngineSetup::kMinHeartbeatS, EngineSetup::kMaxHeartbeatS))
    return bad("heartbeat_timeout_s", s.heartbeat_timeout_s, "0.01 … 60 s");
  if (!within(s.underrun_fault_s, EngineSetup::kMinUnderrunFaultS, EngineSetup::kMaxUnderrunFaultS))
    return bad("underrun_fault_s", s.underrun_fault_s, "1e-4 … 10 s");
  return true;
}

bool scan_busy(State s) {
  return s == State::kCorrecting || s == State::kApproach || s == State::kScanning ||
         s == State::kPaused || s == State::kMoving || s == State::kCalibrating;
}

// A refusal for the engine's state: kFault while a fault is latched, else kBusy.
ParamError state_error(State s, const char* allowed, std::string reason) {
  const ErrorKind kind = s == State::kFault ? ErrorKind::kFault : ErrorKind::kBusy;
  return ParamError{"state", state_name(s), allowed, std::move(reason), kind};
}

}  // namespace

struct Engine::Impl {
  Impl(const EngineSetup& st, Driver& d, const DriverInfo& i, const Limits& h, Snapshot first)
      : setup(st),
        driver(d),
        info(i),
        hard(h),
        settings(first.settings),
        ranges{compensable(first)},
        accepted(first),
        snaps(first) {}

  void loop();
  void begin_periods(bool sched_fifo);  // resets the period state before the first period
  /// One RT period woken at `now` for `deadline` (ns): commands, render, write, status.
  /// Returns the periods missed (now − deadline ≥ one period), which the caller skips.
  std::int64_t period(std::int64_t now, std::int64_t deadline);
  std::int64_t wake(std::int64_t now, std::int64_t deadline);  // latency, overruns: missed
  void take_inputs();                                          // estop, snapshot, commands
  void write_block(std::int64_t now);                          // render, write, account
  void publish();                                              // status, page, events
  std::int64_t clock_now() const;  // CLOCK_MONOTONIC, or the simulated clock when offline
  Result<bool> activate();         // the driver's activate() and a fresh report; the error names it
  State effective_state(const Status& s) const;
  Result<bool> send(const Command& c, State expect);
  Result<bool> play_allowed();
  void start_at(std::array<double, 3> volts, bool amplifier_enable);  // within the hard limits
  Result<std::uint64_t> apply(const Settings& s, const Limits& hard_limits);

  EngineSetup setup;
  Driver& driver;
  DriverInfo info;
  Limits hard;
  Settings settings;
  // The compensable target range [y_min, y_max] of each axis of the snapshot in use (move_to
  // checks against it instead of building the loops again); guarded by settings_mu.
  struct AxisRange {
    double lo, hi;
  };
  static std::array<AxisRange, 2> compensable(const Snapshot& s) {
    return {AxisRange{s.hce[0].y_min(), s.hce[0].y_max()},
            AxisRange{s.hce[1].y_min(), s.hce[1].y_max()}};
  }
  std::array<AxisRange, 2> ranges;
  // The last accepted snapshot: the next one reuses its compensators when the model is the
  // same (make_snapshot), so only a model change builds an HceAxis. Guarded by api_mu.
  Snapshot accepted;
  std::uint64_t version = 1, drift_generation = 0, loops_generation = 0;
  mutable std::mutex api_mu;  // serializes apply() callers (non-RT threads only)
  // Guards `settings` for readers beside apply(): held for a copy, never during the check.
  mutable std::mutex settings_mu;

  rt::TripleBuffer<Snapshot> snaps;
  rt::SpscRing<Command> commands{kCommandRing};
  std::mutex command_mu;  // serializes the ring's producers (non-RT threads only)
  std::uint64_t commands_sent = 0;
  State expected = State::kIdle;
  std::atomic<bool> estop{false};
  rt::SpscRing<Event> events{kEventRing};
  rt::Seqlock<Status> status;
  rt::LatencyHistogram wake_latency;  // written by the period loop only
  std::unique_ptr<Renderer> renderer;
  OutputPage page;  // the persisted outputs (unmapped when none)
  std::optional<std::array<double, 3>> initial_outputs;
  bool initial_amplifier = false;
  std::optional<DriverIo> io;  // the driver's faults, inputs, sensor (made in make())
  // The play handed to the RT thread (play_start), kept alive until its outcome is final (the
  // RT thread's last access); replaced by the next play. Guarded by command_mu.
  std::shared_ptr<PlayBuffer> play;

  std::size_t lead = 0, fifo = 0;
  // The period state, touched only by whichever thread runs period().
  std::int64_t period_ns = 0;
  std::uint64_t fault_samples = 0;
  std::int64_t written_at = 0;
  std::uint32_t queued_after = 0;
  // Offline mode (start_offline): the caller's thread runs the periods on a simulated clock.
  bool offline = false;
  std::int64_t offline_ns = 0, offline_deadline = 0;
  pthread_t thread{};
  bool running = false, locked = false;
  std::atomic<bool> quit{false}, is_ready{false};
  RtReport report;
  mutable std::mutex alive_mu;
  mutable std::uint64_t seen_heartbeat = 0;
  mutable std::int64_t seen_at_ns = 0;
};

void Engine::Impl::begin_periods(bool sched_fifo) {
  Status& st = renderer->status();
  st.sched_fifo = sched_fifo;
  st.memory_locked = report.memory_locked;
  period_ns = std::llround(setup.period_s * 1e9);
  fault_samples =
      static_cast<std::uint64_t>(std::ceil(setup.underrun_fault_s * setup.sample_rate_hz));
  written_at = 0;
  queued_after = 0;
}

void Engine::Impl::loop() {
  rt_thread_begin(setup.stack_bytes);
  int policy = 0;
  sched_param sp{};
  begin_periods(pthread_getschedparam(pthread_self(), &policy, &sp) == 0 && policy == SCHED_FIFO);
  timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  while (!quit.load(std::memory_order_acquire)) {
    rt::add_ns(&next, period_ns);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
    // Skip the missed periods: the next deadline lies ahead.
    rt::add_ns(&next, period(now_ns(), rt::to_ns(next)) * period_ns);
  }
}

std::int64_t Engine::Impl::clock_now() const {
  return offline ? offline_ns : now_ns();
}

std::int64_t Engine::Impl::period(std::int64_t now, std::int64_t deadline) {
  const std::int64_t missed = wake(now, deadline);
  take_inputs();
  write_block(now);
  publish();
  return missed;
}

// The wake-up latency and the periods missed since the deadline.
std::int64_t Engine::Impl::wake(std::int64_t now, std::int64_t deadline) {
  Status& st = renderer->status();
  const std::int64_t late = std::max<std::int64_t>(0, now - deadline);
  wake_latency.record(late);
  st.wake_latency_max_us =
      std::max<std::uint32_t>(st.wake_latency_max_us, static_cast<std::uint32_t>(late / 1000));
  if (late < period_ns) return 0;
  const std::int64_t missed = late / period_ns;
  st.overruns += static_cast<std::uint64_t>(missed);
  events.try_push({Event::Kind::kOverrun, renderer->state(), st.fault, st.frame, st.heartbeat});
  return missed;
}

// What the API thread sent: the emergency stop, a new snapshot, commands.
void Engine::Impl::take_inputs() {
  Renderer& r = *renderer;
  Status& st = r.status();
  if (estop.exchange(false, std::memory_order_acq_rel)) r.fault(Fault::kEmergencyStop);
  if (snaps.update()) r.use(snaps.read());
  Command c;
  for (std::size_t k = 0; k < kCommandsPerPeriod && commands.try_pop(c); ++k) {
    if (!r.command(c)) ++st.commands_refused;
    ++st.commands_done;
  }
}

// Renders what the driver lacks of the lead and writes it; accounts the samples it lacked.
void Engine::Impl::write_block(std::int64_t now) {
  Renderer& r = *renderer;
  Status& st = r.status();
  // Samples the output lacked: the time since the last write minus what it left queued,
  // judged when the driver is found dry and when it says so (kUnderrun).
  auto account_lost = [&](std::int64_t t) {
    if (written_at == 0) return;
    const double lost =
        std::floor(static_cast<double>(t - written_at) * 1e-9 * setup.sample_rate_hz -
                   static_cast<double>(queued_after));
    if (lost >= 1.0) r.output_lost(static_cast<std::uint64_t>(lost), fault_samples);
    written_at = t;
    queued_after = 0;
  };
  const std::uint32_t queued = driver.queued_samples();
  if (queued == 0) account_lost(now);
  std::size_t want = lead > queued ? lead - queued : 0;
  if (fifo > 0) want = std::min<std::size_t>(want, fifo > queued ? fifo - queued : 0);
  OutputBlock block;
  const std::size_t n = r.render(want, &block);
  const std::int64_t t0 = setup.stage_timing ? clock_now() : 0;
  const DriverCode code = n > 0 ? driver.write(block) : DriverCode::kOk;
  if (setup.stage_timing) {
    const auto d = static_cast<std::uint32_t>(std::min<std::int64_t>(clock_now() - t0, 0xFFFFFFFF));
    st.stage_last.driver_ns = d;
    st.stage_max.driver_ns = std::max(st.stage_max.driver_ns, d);
  }
  const std::int64_t t1 = code == DriverCode::kUnderrun ? clock_now() : 0;
  if (code == DriverCode::kUnderrun) account_lost(t1);
  r.driver_result(code, setup.lead_periods);
  // What the output holds from `now` on: the samples queued then plus the block (or, after an
  // underrun, the block from t1). Judged from `now`, not from when write() returned, so that
  // a write that returned late (a starved thread, a blocking device) cannot hide the samples
  // the output lacked meanwhile.
  if (code == DriverCode::kUnderrun) {
    written_at = t1;
    queued_after = static_cast<std::uint32_t>(n);
  } else if (n > 0) {
    written_at = now;
    queued_after = queued + (code == DriverCode::kOk ? static_cast<std::uint32_t>(n) : 0);
  }
  io->poll(driver, r, st);  // fault events, inputs, sensor and true position
}

// Publishes the period's status (seqlock and output page) and hands the events on.
void Engine::Impl::publish() {
  Renderer& r = *renderer;
  Status& st = r.status();
  ++st.heartbeat;
  status.store(st);
  page.store(st);
  for (const Event& e : r.events())
    events.try_push(e);  // a full ring drops the event: the RT thread never waits
  r.clear_events();
  is_ready.store(true, std::memory_order_release);
}

State Engine::Impl::effective_state(const Status& s) const {
  if (estop.load(std::memory_order_acquire)) return State::kFault;
  return s.commands_done < commands_sent ? expected : s.state;
}

Result<bool> Engine::Impl::send(const Command& c, State expect) {
  if (!commands.try_push(c)) {
    return ParamError{"command", "queue full", "a free slot in the engine's command queue",
                      "the RT thread is not taking commands (is it running?)", ErrorKind::kBusy};
  }
  ++commands_sent;
  expected = expect;
  return true;
}

Engine::Engine() = default;
Engine::~Engine() {
  shutdown();
}

Result<std::unique_ptr<Engine>> Engine::make(const EngineSetup& setup, Driver& driver,
                                             const DriverInfo& info, const Settings& initial) {
  return make(setup, driver, info, initial, initial.limits);
}

Result<std::unique_ptr<Engine>> Engine::make(const EngineSetup& setup, Driver& driver,
                                             const DriverInfo& info, const Settings& initial,
                                             const Limits& hard) {
  if (auto r = check_setup(setup, info); !r) return r.error();
  // The hard limits themselves must be coherent (each within itself).
  if (auto r = check_limits(hard, hard); !r) return r.error();
  auto snap = make_snapshot(initial, setup, hard);
  if (!snap) return snap.error();
  if (auto r = check_frame_range(snap.value(), {}); !r) return r.error();
  snap.value().version = 1;
  std::unique_ptr<Engine> e(new Engine());
  e->impl_ = std::make_unique<Impl>(setup, driver, info, hard, snap.value());
  Impl& m = *e->impl_;
  const auto spp = static_cast<std::size_t>(std::llround(setup.sample_rate_hz * setup.period_s));
  m.lead = spp * static_cast<std::size_t>(setup.lead_periods);
  m.fifo = info.fifo_samples;
  if (m.fifo > 0) m.lead = std::min(m.lead, m.fifo);
  m.renderer = std::make_unique<Renderer>(setup, m.snaps.read(), m.lead);
  m.renderer->set_input_latency(info.input_latency_samples);
  const auto input = [&](int k) {
    return k >= 0 && static_cast<std::size_t>(k) < info.inputs.size();
  };
  if (info.has_position_sensor && input(info.sensor_input_x) && input(info.sensor_input_y))
    m.renderer->attach_sensor();
  m.io.emplace(info, std::max(m.lead, m.fifo));
  m.status.store(m.renderer->status());
  if (!setup.output_page_path.empty()) m.page = OutputPage::open(setup.output_page_path);
  return e;
}

Result<std::vector<std::string>> Engine::set_initial_outputs(const std::array<double, 3>& volts,
                                                             bool amplifier_enable) {
  Impl& m = *impl_;
  if (m.running) return ParamError{"engine", "running", "an engine not yet started", {}};
  static constexpr const char* kNames[3] = {"x", "y", "z"};
  std::array<double, 3> v = volts;
  std::vector<std::string> notes;
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(v[c]))
      return bad(std::string("initial_outputs.") + kNames[c], v[c], "a finite voltage");
  }
  for (int c = 0; c < 3; ++c) {
    const ChannelLimits& l = m.hard.channel[c];
    const double clamped = std::clamp(v[c], l.min_V, l.max_V);
    if (clamped != v[c]) {
      notes.push_back(std::string(kNames[c]) + " output " + check::num(v[c]) +
                      " V is beyond the hard limits [" + check::num(l.min_V) + ", " +
                      check::num(l.max_V) + "] V: starting from " + check::num(clamped) + " V");
    }
    v[c] = clamped;
  }
  m.start_at(v, amplifier_enable);
  m.driver.assume_outputs(v);
  m.initial_outputs = v;
  m.initial_amplifier = amplifier_enable;
  return notes;
}

// The renderer starts from these outputs (clamped into the hard limits) and ramps them to park.
void Engine::Impl::start_at(std::array<double, 3> volts, bool amplifier_enable) {
  for (int c = 0; c < 3; ++c)
    volts[c] = std::clamp(volts[c], hard.channel[c].min_V, hard.channel[c].max_V);
  renderer->start_from(volts, amplifier_enable);
  status.store(renderer->status());
}

const std::optional<std::array<double, 3>>& Engine::initial_outputs() const {
  return impl_->initial_outputs;
}

const OutputPage& Engine::output_page() const {
  return impl_->page;
}

Result<bool> Engine::Impl::activate() {
  const DriverCode c = driver.activate();
  if (c != DriverCode::kOk) {
    return ParamError{"driver", driver_code_text(c), "a driver that activates",
                      driver.last_error()};
  }
  // A driver that reads back its outputs says where they are: that overrides the output page.
  if (const auto v = DriverIo::read_back(driver, info)) {
    start_at(*v, initial_amplifier);
    bool at_park = true;
    for (int k = 0; k < 3; ++k)
      at_park = at_park && (*v)[k] == hard.channel[k].park_V;
    if (!at_park || initial_outputs) initial_outputs = *v;
  }
  report = RtReport{};
  return true;
}

Result<RtReport> Engine::start() {
  Impl& m = *impl_;
  if (m.running) return m.report;
  if (auto a = m.activate(); !a) return a.error();
  if (m.setup.lock_memory) {
    m.locked = lock_memory(&m.report.memory_reason);
    m.report.memory_locked = m.locked;
  } else {
    m.report.memory_reason = "not requested (engine.lock_memory = false)";
  }
  m.quit.store(false);
  m.page.begin(m.status.load());  // mapped at make(), locked by mlockall(MCL_CURRENT)
  const RtThreadResult t = start_rt_thread(
      {m.setup.stack_bytes, m.setup.rt_priority, m.setup.cpu},
      [](void* self) -> void* {
        static_cast<Impl*>(self)->loop();
        return nullptr;
      },
      &m, &m.thread);
  if (!t.started) {
    m.driver.deactivate();
    if (m.locked) unlock_memory();
    m.locked = false;
    return ParamError{"engine", "RT thread", "a thread that starts", t.error};
  }
  m.report.sched_fifo = t.sched_fifo;
  m.report.sched_reason = t.sched_reason;
  m.running = true;
  return m.report;
}

Result<RtReport> Engine::start_offline(std::int64_t clock_ns) {
  Impl& m = *impl_;
  if (m.running) return m.report;
  if (auto a = m.activate(); !a) return a.error();
  m.report.sched_reason = "offline: no RT thread (Engine::start_offline)";
  m.report.memory_reason = m.report.sched_reason;
  m.offline = true;
  m.offline_ns = m.offline_deadline = clock_ns;
  m.begin_periods(false);
  m.running = true;
  return m.report;
}

void Engine::step(std::size_t periods) {
  Impl& m = *impl_;
  if (!m.running || !m.offline) return;
  for (std::size_t k = 0; k < periods; ++k) {
    m.offline_deadline += m.period_ns;
    m.offline_ns = std::max(m.offline_ns, m.offline_deadline);
    m.offline_deadline += m.period(m.offline_ns, m.offline_deadline) * m.period_ns;
  }
}

void Engine::stall(double seconds) {
  Impl& m = *impl_;
  if (m.offline) m.offline_ns += std::llround(seconds * 1e9);
}

std::int64_t Engine::clock_ns() const {
  return impl_->clock_now();
}

void Engine::shutdown(double timeout_s) {
  Impl& m = *impl_;
  if (!m.running) return;
  {
    std::lock_guard lock(m.command_mu);
    m.send({Command::Kind::kStop, {}}, State::kParking);
  }
  auto parked = [&m] {
    const Status s = m.status.load();
    return s.commands_done >= m.commands_sent && s.parked &&
           (s.state == State::kIdle || s.state == State::kFault);
  };
  if (m.offline) {  // the same ramp, run here on the simulated clock
    const auto periods = static_cast<std::size_t>(std::ceil(timeout_s / m.setup.period_s));
    for (std::size_t k = 0; k < periods && !parked(); ++k)
      step(1);
  } else {
    const std::int64_t end = now_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
    while (now_ns() < end && !parked())
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    m.quit.store(true, std::memory_order_release);
    pthread_join(m.thread, nullptr);
  }
  m.offline = false;
  m.running = false;
  m.is_ready.store(false);
  m.driver.deactivate();
  m.page.close_clean(m.status.load());
  if (m.locked) unlock_memory();
  m.locked = false;
}

Result<std::uint64_t> Engine::Impl::apply(const Settings& s, const Limits& hard_limits) {
  std::lock_guard lock(api_mu);
  auto snap = make_snapshot(s, setup, hard_limits, &accepted);
  if (!snap) return snap.error();
  const Status now = status.load();
  State st;
  {
    std::lock_guard cl(command_mu);
    st = effective_state(now);
  }
  if (scan_busy(st)) {
    const std::string why =
        std::string("the engine is ") + state_name(st) + ": stop the scan first";
    if (!same_model(snap->settings, settings)) {
      return ParamError{"model.loops", "changed", "the loops and HCE options in use",
                        "model.loops cannot change while scanning (" + why + ")", ErrorKind::kBusy};
    }
    if (!same_trajectory(snap->settings.trajectory, settings.trajectory)) {
      return ParamError{"trajectory", "changed", "the trajectory in use",
                        "the trajectory cannot change while scanning (" + why + ")",
                        ErrorKind::kBusy};
    }
  }
  auto range = check_frame_range(snap.value(), now.drift.applied);
  if (!range) return range.error();

  Snapshot& out = snaps.write_slot();
  out = snap.value();
  if (!same_drift(s.drift, settings.drift)) ++drift_generation;
  if (!same_model(s, settings)) ++loops_generation;
  out.version = ++version;
  out.drift_generation = drift_generation;
  out.loops_generation = loops_generation;
  snaps.publish();
  {
    std::lock_guard sl(settings_mu);
    settings = snap->settings;
    ranges = compensable(snap.value());
  }
  accepted = std::move(snap.value());
  hard = hard_limits;
  return version;
}

Result<std::uint64_t> Engine::apply(const Settings& s) {
  return impl_->apply(s, impl_->hard);
}

Result<std::uint64_t> Engine::apply(const Settings& s, const Limits& hard) {
  if (auto r = check_limits(hard, hard); !r) return r.error();
  return impl_->apply(s, hard);
}

Settings Engine::settings() const {
  std::lock_guard lock(impl_->settings_mu);
  return impl_->settings;
}

const Limits& Engine::hard_limits() const {
  return impl_->hard;
}

RangeCheck Engine::check_range(const Settings& s) const {
  std::lock_guard lock(impl_->api_mu);
  auto snap = make_snapshot(s, impl_->setup, impl_->hard, &impl_->accepted);
  if (!snap) return RangeCheck{false, {}, {}};
  return frame_range(snap.value(), impl_->status.load().drift.applied);
}

Result<bool> Engine::scan_start() {
  Impl& m = *impl_;
  std::lock_guard lock(m.command_mu);
  const State st = m.effective_state(m.status.load());
  if (st == State::kFault) {
    return state_error(st, "idle or paused",
                       "a latched fault needs fault.reset (once the outputs are parked)");
  }
  if (st != State::kIdle && st != State::kPaused)
    return state_error(st, "idle or paused", "stop the running scan or move first");
  return m.send({Command::Kind::kStart, {}}, State::kCorrecting);
}

Result<bool> Engine::scan_stop() {
  Impl& m = *impl_;
  std::lock_guard lock(m.command_mu);
  const State st = m.effective_state(m.status.load());
  if (st == State::kFault) return state_error(st, "not in fault", "the outputs park already");
  if (st == State::kIdle || st == State::kParking) return true;
  return m.send({Command::Kind::kStop, {}}, State::kParking);
}

Result<bool> Engine::scan_pause() {
  Impl& m = *impl_;
  std::lock_guard lock(m.command_mu);
  const State st = m.effective_state(m.status.load());
  if (st != State::kScanning) return state_error(st, "scanning", "only a running scan pauses");
  return m.send({Command::Kind::kPause, {}}, State::kPaused);
}

Result<bool> Engine::scan_resume() {
  Impl& m = *impl_;
  std::lock_guard lock(m.command_mu);
  const State st = m.effective_state(m.status.load());
  if (st != State::kPaused) return state_error(st, "paused", "only a paused scan resumes");
  if (m.status.load().commands_done >= m.commands_sent && !m.status.load().resumable) {
    return state_error(st, "paused within a scan",
                       "a move left the scan: scan.start begins a new one");
  }
  return m.send({Command::Kind::kResume, {}}, State::kScanning);
}

Result<bool> Engine::move_to(const MoveRequest& r) {
  Impl& m = *impl_;
  std::lock_guard lock(m.command_mu);
  const Status now = m.status.load();
  const State st = m.effective_state(now);
  if (st != State::kIdle && st != State::kPaused) {
    return state_error(st, "idle or paused",
                       "move.to is refused while scanning or moving: pause or stop first");
  }
  Settings s;
  std::array<Impl::AxisRange, 2> range;
  {
    std::lock_guard sl(m.settings_mu);
    s = m.settings;
    range = m.ranges;
  }
  auto win = Window::make(s.window);
  PointMoveConfig pc{{r.x_nm, r.y_nm}, {r.x_nm, r.y_nm}, r.speed_nm_s,          r.approach_rad,
                     r.approach_nm,    r.settle_s,       m.setup.sample_rate_hz};
  auto pm = PointMove::make(pc);
  if (!pm) return pm.error();
  // The path's box (approach start and target) must map into the compensable range.
  const AxisBox b = pm->box();
  // The compensable range of each axis of the snapshot in use (HceAxis::y_min/y_max).
  auto outside = [](const Impl::AxisRange& a, double t) { return t < a.lo || t > a.hi; };
  for (double x : {b.x_min, b.x_max}) {
    for (double y : {b.y_min, b.y_max}) {
      const AxisNm t = win->axis_at_sample({x, y});
      const double tx = t.x + now.drift.applied.x, ty = t.y + now.drift.applied.y;
      if (outside(range[0], tx) || outside(range[1], ty)) {
        return ParamError{"x_nm", check::num(r.x_nm) + ", y_nm = " + check::num(r.y_nm),
                          "a point whose path stays in the compensable range",
                          "the path reaches axis targets (" + check::num(tx) + ", " +
                              check::num(ty) +
                              ") nm, outside the compensable range of model.loops (y0 ± by)",
                          ErrorKind::kRange};
      }
    }
  }
  return m.send({Command::Kind::kMove, r}, State::kMoving);
}

namespace {

bool play_final(const std::shared_ptr<PlayBuffer>& p) {
  if (!p) return true;
  const PlayOutcome o = p->outcome.load(std::memory_order_acquire);
  return o != PlayOutcome::kPending && o != PlayOutcome::kRunning;
}

}  // namespace

// The state a play may start in: idle, no play still running. Under command_mu.
Result<bool> Engine::Impl::play_allowed() {
  const State st = effective_state(status.load());
  if (st == State::kFault) {
    return state_error(st, "idle",
                       "a latched fault needs fault.reset (once the outputs are parked)");
  }
  if (!play_final(play)) return state_error(State::kCalibrating, "idle", "a play runs already");
  if (st != State::kIdle) return state_error(st, "idle", "stop the scan or move first");
  return true;
}

Result<bool> Engine::play_start(std::shared_ptr<PlayBuffer> play) {
  Impl& m = *impl_;
  if (!play) return ParamError{"play", "null", "a drive to play", {}};
  const DriverInfo& d = m.info;
  if (!d.has_position_sensor || d.sensor_input_x < 0 || d.sensor_input_y < 0) {
    return ParamError{"driver", d.name, "a driver with a position sensor (sensor_input_x/y)",
                      "a play records the sensor; without one, calibrate from images"};
  }
  {
    std::lock_guard lock(m.command_mu);
    if (auto r = m.play_allowed(); !r) return r;
  }
  Limits limits;
  {
    std::lock_guard sl(m.settings_mu);
    limits = m.settings.limits;
  }
  // The drive is checked and sized without the command lock: scan.stop never waits behind it.
  if (auto r = check_play(*play, limits, m.setup.sample_rate_hz); !r) return r;
  prepare_play(*play);
  std::lock_guard lock(m.command_mu);
  if (auto r = m.play_allowed(); !r) return r;
  Command c{Command::Kind::kPlay, {}, play.get()};
  if (auto r = m.send(c, State::kCalibrating); !r) return r;
  m.play = std::move(play);  // freed here, never by the RT thread
  return true;
}

void Engine::emergency_stop() {
  impl_->estop.store(true, std::memory_order_release);
}

Result<bool> Engine::fault_reset() {
  Impl& m = *impl_;
  std::lock_guard lock(m.command_mu);
  const Status now = m.status.load();
  const State st = m.effective_state(now);
  if (st != State::kFault) return state_error(st, "fault", "no fault is latched");
  if (m.estop.load() || !now.parked) {
    // In fault, as asked, but not yet parked: a wait, not a fault to reset first.
    ParamError e = state_error(st, "fault with every output parked",
                               "the outputs are still ramping to park: retry once status.parked");
    e.kind = ErrorKind::kBusy;
    return e;
  }
  return m.send({Command::Kind::kFaultReset, {}}, State::kIdle);
}

Status Engine::status() const {
  return impl_->status.load();
}

rt::LatencyCounts Engine::wake_latency() const {
  return impl_->wake_latency.read();
}

bool Engine::alive() const {
  const Impl& m = *impl_;
  if (!m.running) return false;
  if (m.offline) return true;  // the caller runs the periods: nothing can stall them
  const std::uint64_t hb = m.status.load().heartbeat;
  const std::int64_t now = now_ns();
  std::lock_guard lock(m.alive_mu);
  if (hb != m.seen_heartbeat || m.seen_at_ns == 0) {
    m.seen_heartbeat = hb;
    m.seen_at_ns = now;
  }
  return static_cast<double>(now - m.seen_at_ns) * 1e-9 <= m.setup.heartbeat_timeout_s;
}

bool Engine::ready() const {
  return impl_->is_ready.load(std::memory_order_acquire);
}

const RtReport& Engine::rt_report() const {
  return impl_->report;
}

const DriverInfo& Engine::driver_info() const {
  return impl_->info;
}

std::string Engine::driver_error() const {
  return impl_->driver.last_error();
}

const EngineSetup& Engine::setup() const {
  return impl_->setup;
}

bool Engine::poll_event(Event* e) {
  return impl_->events.try_pop(*e);
}

}  // namespace spmscan::engine
