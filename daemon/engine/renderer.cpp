// renderer.cpp: the states of the engine (correction, approach, scan, pause, move, play, park,
// fault) and the pipeline they drive, block by block.
#include "engine/renderer.hpp"

#include <algorithm>
#include <cmath>

#include "engine/pipeline.hpp"
#include "rt/clock.hpp"

namespace spmscan::engine {
namespace {

bool driving(State s) {
  return s == State::kApproach || s == State::kScanning || s == State::kMoving;
}

// The outputs move on their own drive: a clamp latches kLimit, a long underrun kUnderrun.
bool moving_drive(State s) {
  return driving(s) || s == State::kCalibrating;
}

bool same_window(const WindowConfig& a, const WindowConfig& b) {
  return a.size_x_nm == b.size_x_nm && a.size_y_nm == b.size_y_nm &&
         a.centre_x_nm == b.centre_x_nm && a.centre_y_nm == b.centre_y_nm &&
         a.rotation_rad == b.rotation_rad && a.calibration == b.calibration &&
         a.plane_gx == b.plane_gx && a.plane_gy == b.plane_gy;
}

}  // namespace

Renderer::Renderer(const EngineSetup& setup, const Snapshot& initial, std::size_t capacity)
    : setup_(setup),
      fs_(setup.sample_rate_hz),
      snap_(&initial),
      cap_(std::max<std::size_t>(capacity, 1)),
      hce_(initial.hce),
      tables_(2),
      corr_{initial.correction, initial.correction},
      traj_(initial.trajectory),
      wcfg_(initial.window.config()),
      win_(initial.window),
      win_prev_(initial.window) {
  for (auto* b : {&u_, &v_, &tx_, &ty_, &cx_, &cy_, &lx_, &ly_, &px_, &py_, &hx_, &hy_})
    b->assign(cap_, 0.0);
  for (auto& b : volts_)
    b.assign(cap_, 0.0);
  tags_.assign(cap_, RasterTag{0, kNoPixel, 0});
  for (int i = 0; i < 2; ++i)
    hce_[i].copy_rt(initial.hce[i], &tables_[i]);
  for (int c = 0; c < 3; ++c) {
    const ChannelLimits& l = initial.settings.limits.channel[c];
    out_[c] = l.park_V;
    lo_[c] = l.min_V;
    hi_[c] = l.max_V;
  }
  for (int i = 0; i < 2; ++i) {  // at rest where the park drive puts the axis
    const LinearGain& g = initial.linear[i];
    creep_[i].take(initial.creep[i], initial.settings.creep[i]);
    creep_[i].rest_at(
        std::clamp(g.y0 + (out_[i] - g.x0) / g.v_per_nm, hce_[i].y_min(), hce_[i].y_max()));
  }
  thermal_.take(initial.thermal);
  thermal_cfg_ = initial.settings.thermal;
  sensor_drift_.take(initial.settings.drift_sensor);
  blend_ = initial.settings.hce_enabled ? 1.0 : 0.0;
  drift_generation_ = initial.drift_generation;
  publish_status();
}

void Renderer::start_from(const std::array<double, 3>& volts, bool amplifier_enable) {
  out_ = volts;
  if (!at_park()) {
    if (amplifier_enable) set_state(State::kParking);
    enable_ = amplifier_enable;
  }
  publish_status();
}

void Renderer::use(const Snapshot& s) {
  snap_ = &s;
  if (!same_thermal(s.settings.thermal, thermal_cfg_)) {  // new constants: from ambient again
    thermal_.take(s.thermal);
    thermal_cfg_ = s.settings.thermal;
  }
  sensor_drift_.take(s.settings.drift_sensor);
  if (s.drift_generation != drift_generation_) {  // new drift settings: their clock restarts
    drift_generation_ = s.drift_generation;
    drift_epoch_ = sample_;
  }
}

bool Renderer::drives() const {
  return driving(state_);
}

bool Renderer::at_park() const {
  for (int c = 0; c < 3; ++c)
    if (out_[c] != snap_->settings.limits.channel[c].park_V) return false;
  return true;
}

void Renderer::set_state(State s) {
  if (s == state_) return;
  state_ = s;
  event(Event::Kind::kStateChanged);
}

void Renderer::event(Event::Kind k) {
  if (n_events_ == events_.size()) return;  // the API thread is behind: drop, never block
  events_[n_events_++] = {k, state_, fault_, status_.frame, status_.heartbeat};
}

void Renderer::fault(Fault f) {
  if (state_ == State::kFault) return;
  fault_ = f;
  play_.finish(PlayOutcome::kFault);
  memory_valid_ = false;
  resumable_ = false;
  move_pending_ = false;
  set_state(State::kFault);
  event(Event::Kind::kFaultLatched);
  publish_status();  // a fault latched between blocks (a driver's fault event) shows at once
}

void Renderer::driver_result(DriverCode c, int queue_full_limit) {
  if (c != DriverCode::kOk && c != DriverCode::kUnderrun) {  // the block was not output
    out_ = out_before_;
    if (state_ == State::kIdle && !at_park()) set_state(State::kParking);
  }
  if (c == DriverCode::kQueueFull) {
    if (++queue_full_run_ >= queue_full_limit) fault(Fault::kDriverQueueFull);
  } else {
    queue_full_run_ = 0;
    if (c == DriverCode::kDeviceError || c == DriverCode::kNotActive ||
        c == DriverCode::kRateTooHigh)
      fault(Fault::kDriverError);
  }
  publish_status();
}

void Renderer::output_lost(std::uint64_t samples, std::uint64_t fault_samples) {
  status_.underrun_samples += samples;
  const bool moving = moving_drive(state_) || state_ == State::kCorrecting;
  if (moving && samples >= fault_samples) {
    fault(Fault::kUnderrun);
    return;
  }
  if (state_ != State::kScanning) return;
  // Keep the scan in time with the output clock: run the trajectory past the lost samples.
  for (std::uint64_t left = samples; left > 0;) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(left, cap_));
    const std::uint64_t frame = tstate_.frame;
    const std::size_t got = traj_.fill(tstate_, {u_.data(), n}, {v_.data(), n}, {tags_.data(), n});
    if (tstate_.frame != frame) {
      status_.frame += tstate_.frame - frame;
      event(Event::Kind::kFrameDone);
    }
    if (got == 0) break;
    left -= got;
  }
}

bool Renderer::command(const Command& c) {
  using K = Command::Kind;
  switch (c.kind) {
    case K::kStart:
      if (state_ != State::kIdle && state_ != State::kPaused) return false;
      traj_ = snap_->trajectory;
      sensor_drift_.scan_start();
      status_.frame = 0;
      move_pending_ = false;
      start_correction();
      return true;
    case K::kStop:
      if (state_ == State::kIdle || state_ == State::kFault || state_ == State::kParking)
        return state_ != State::kFault;
      play_.finish(PlayOutcome::kStopped);
      memory_valid_ = false;
      resumable_ = false;
      move_pending_ = false;
      set_state(State::kParking);
      return true;
    case K::kPlay:
      return start_play(c.play);
    case K::kPause:
      if (state_ != State::kScanning) return false;
      resumable_ = true;
      set_state(State::kPaused);
      return true;
    case K::kResume:
      if (state_ != State::kPaused || !resumable_) return false;
      set_state(State::kScanning);
      return true;
    case K::kMove:
      if (state_ != State::kIdle && state_ != State::kPaused) return false;
      move_req_ = c.move;
      resumable_ = false;
      if (!memory_valid_) {
        move_pending_ = true;
        start_correction();
        return true;
      }
      return start_move();
    case K::kFaultReset: {
      if (state_ != State::kFault || !at_park()) return false;
      fault_ = Fault::kNone;
      set_state(State::kIdle);
      return true;
    }
  }
  return false;
}

void Renderer::start_correction() {
  for (int i = 0; i < 2; ++i) {
    // The model in use from here on (changes are refused until the scan ends).
    hce_[i].copy_rt(snap_->hce[i], &tables_[i]);
    corr_[i] = snap_->correction;
    corr_[i].start(hce_[i], out_[i], -1.0);
    creep_[i].take(snap_->creep[i], snap_->settings.creep[i]);
    corr_x0_[i] = out_[i];
    corr_xsat_[i] = hce_[i].inverse().saturation_drive(-1.0);
    corr_h0_[i] = creep_[i].h();
  }
  memory_valid_ = false;
  set_state(State::kCorrecting);
}

// At a frame's end (the block ended there): the error the open minor loops leave (1995 end of
// §III), the larger of the two axes; over correction.max_error_nm, the compulsory correction
// runs now, between frames, and the scan goes on with the next frame after its approach.
void Renderer::frame_end(std::uint64_t next_sample) {
  frame_ended_ = false;
  double est = 0.0;
  for (int i = 0; i < 2; ++i)
    est = std::max(est, correction_error_estimate(hce_[i], snap_->settings.correction));
  status_.correction_estimate_nm = est;
  const double max = snap_->settings.correction_max_error_nm;
  if (!(max > 0.0 && est > max) || state_ != State::kScanning) return;
  ++status_.frame_corrections;
  status_.frame_correction_sample = next_sample;
  start_correction();
}

void Renderer::start_approach() {
  sensor_drift_.approached();
  approach_from_ = {hce_[0].y_min(), hce_[1].y_min()};
  double u0 = 0, v0 = 0;
  traj_.start_point(&u0, &v0);
  const AxisNm end = win_.at(u0, v0);
  const double dist = std::max(std::abs(end.x + off_.x - approach_from_.x),
                               std::abs(end.y + off_.y - approach_from_.y));
  // Straight in target space at the centre slew rate: both axes arrive together.
  const double samples =
      std::max(1.0, std::ceil(dist / snap_->settings.limits.centre_slew_nm_s * fs_));
  approach_f_ = 0.0;
  approach_step_ = 1.0 / samples;
  tstate_ = TrajectoryState{};
  set_state(State::kApproach);
}

AxisNm Renderer::sample_of_target(AxisNm t) const {
  const auto& m = win_.config().calibration;
  const double det = m[0] * m[3] - m[1] * m[2];
  const double x = t.x - off_.x, y = t.y - off_.y;
  return {(m[3] * x - m[1] * y) / det, (m[0] * y - m[2] * x) / det};
}

bool Renderer::start_move() {
  PointMoveConfig pc;
  pc.from = sample_of_target(target_);
  pc.to = {move_req_.x_nm, move_req_.y_nm};
  pc.speed_nm_s = move_req_.speed_nm_s;
  pc.approach_rad = move_req_.approach_rad;
  pc.approach_nm = move_req_.approach_nm;
  pc.settle_s = move_req_.settle_s;
  pc.sample_rate_hz = fs_;
  auto m = PointMove::make(pc);  // validated by the API thread already: no error path here
  if (!m) {
    set_state(State::kPaused);
    return false;
  }
  move_.emplace(m.value());
  move_index_ = 0;
  set_state(State::kMoving);
  return true;
}

void Renderer::update_limits(double dt) {
  for (int c = 0; c < 3; ++c) {
    const ChannelLimits& l = snap_->settings.limits.channel[c];
    const double step = l.slew_V_per_s * dt;
    // Widening takes effect at once; narrowing moves the bound at the channel's slew rate.
    if (l.min_V <= lo_[c])
      lo_[c] = l.min_V;
    else
      slew_towards(&lo_[c], l.min_V, step);
    if (l.max_V >= hi_[c])
      hi_[c] = l.max_V;
    else
      slew_towards(&hi_[c], l.max_V, step);
  }
}

void Renderer::update_window(double dt) {
  const Snapshot& s = *snap_;
  const Limits& lim = s.settings.limits;
  win_prev_ = win_;
  off_prev_ = off_;
  win_moving_ = false;
  const AxisNm user = s.drift.at(static_cast<double>(sample_ - drift_epoch_) / fs_);
  const double t = static_cast<double>(sample_) / fs_;
  DriftStatus ds = s.drift_limiter.apply({user, thermal_.offset(), {}, sensor_drift_.offset(t)});
  const SensorDriftState& se = sensor_drift_.estimate();
  ds.sensor = {sensor_drift_.on(), se.velocity_nm_s, se.frames, se.rejected};
  drift_user_ = user;
  if (state_ == State::kPaused) {  // holding: nothing moves until resume
    ds.applied = off_;
    status_.drift = ds;
    return;
  }
  const WindowConfig& want = s.window.config();
  if (!drives()) {  // nothing follows the window: take the new one at once
    off_ = ds.applied;
    if (!same_window(wcfg_, want)) {
      wcfg_ = want;
      win_ = s.window;
      sensor_drift_.geometry_changed();
    }
    status_.drift = ds;
    return;
  }
  slew_point(&off_, ds.applied, lim.centre_slew_nm_s * dt);
  ds.applied = off_;
  status_.drift = ds;
  win_moving_ = !(off_ == off_prev_);
  if (same_window(wcfg_, want)) return;
  WindowConfig w = want;  // calibration and plane are taken as they are; these three slew
  AxisNm centre{wcfg_.centre_x_nm, wcfg_.centre_y_nm};
  slew_point(&centre, {want.centre_x_nm, want.centre_y_nm}, lim.centre_slew_nm_s * dt);
  w.centre_x_nm = centre.x;
  w.centre_y_nm = centre.y;
  w.size_x_nm = wcfg_.size_x_nm;
  w.size_y_nm = wcfg_.size_y_nm;
  w.rotation_rad = wcfg_.rotation_rad;
  slew_towards(&w.size_x_nm, want.size_x_nm, lim.size_slew_nm_s * dt);
  slew_towards(&w.size_y_nm, want.size_y_nm, lim.size_slew_nm_s * dt);
  slew_towards(&w.rotation_rad, want.rotation_rad, lim.rotation_slew_rad_s * dt);
  // Between two validated windows every intermediate one is valid: make() takes no error path.
  auto made = Window::make(w);
  if (!made) return;
  wcfg_ = w;
  sensor_drift_.geometry_changed();
  win_ = same_window(w, want) ? s.window : made.value();
  win_moving_ = true;
}

void Renderer::fill_const(std::span<double> v, double x) {
  std::fill(v.begin(), v.end(), x);
}

// The HCE's input of one axis: the targets through the creep inverse (tx_/ty_ when it is off).
const double* Renderer::creep_inverse(int axis, std::size_t n) {
  const double* t = axis == 0 ? tx_.data() : ty_.data();
  CreepStage& c = creep_[axis];
  if (!c.on()) {
    if (n > 0) c.follow(t[n - 1], n);
    return t;
  }
  double* h = axis == 0 ? hx_.data() : hy_.data();
  status_.creep_held_samples +=
      c.compensate({t, n}, {h, n}, hce_[axis].y_min(), hce_[axis].y_max());
  return h;
}

// Outside the drive states the creep model follows the displacement the outputs cause: the
// correction's ramp from where the axis was towards the saturation point (as a fraction of its
// drive), else the output's change through the linear gain; a paused axis holds.
void Renderer::follow_creep(State rendering, std::size_t n) {
  if (driving(rendering) || n == 0) return;
  for (int i = 0; i < 2; ++i) {
    CreepStage& c = creep_[i];
    const HceAxis& a = hce_[i];
    double h = c.h();
    if (rendering == State::kCorrecting) {
      const double span = corr_xsat_[i] - corr_x0_[i];
      const double f = span == 0.0 ? 1.0 : std::clamp((out_[i] - corr_x0_[i]) / span, 0.0, 1.0);
      h = corr_h0_[i] + f * (a.y_min() - corr_h0_[i]);
    } else {
      h += (out_[i] - out_before_[i]) / snap_->linear[i].v_per_nm;
    }
    c.follow(std::clamp(h, a.y_min(), a.y_max()), n);
  }
}

void Renderer::drive_xy(std::size_t n, double* hce_clamps) {
  const Snapshot& s = *snap_;
  const std::uint64_t t0 = stamp();
  const double* hx = creep_inverse(0, n);
  const double* hy = creep_inverse(1, n);
  hin_ = {hx, hy};
  const HceBlockReport rx = hce_[0].drive_block({hx, n}, {cx_.data(), n});
  const HceBlockReport ry = hce_[1].drive_block({hy, n}, {cy_.data(), n});
  const double target = s.settings.hce_enabled ? 1.0 : 0.0;
  if (blend_ == 1.0 && target == 1.0) {  // settled on the compensated drive
    compensated_drive(s.linear[0], {tx_.data(), n}, {cx_.data(), n}, {volts_[0].data(), n});
    compensated_drive(s.linear[1], {ty_.data(), n}, {cy_.data(), n}, {volts_[1].data(), n});
  } else {
    linear_drive(s.linear[0], {tx_.data(), n}, {lx_.data(), n});
    linear_drive(s.linear[1], {ty_.data(), n}, {ly_.data(), n});
    const double step = 1.0 / s.crossfade_samples;
    crossfade({cx_.data(), n}, {lx_.data(), n}, blend_, target, step, {volts_[0].data(), n});
    blend_ =
        crossfade({cy_.data(), n}, {ly_.data(), n}, blend_, target, step, {volts_[1].data(), n});
  }
  *hce_clamps += rx.clamped_low + rx.clamped_high + ry.clamped_low + ry.clamped_high;
  stage(&StageTimes::hce_ns, t0, stamp());
}

std::size_t Renderer::render_scan(std::size_t n) {
  const std::uint64_t t0 = stamp();
  const std::uint64_t frame = tstate_.frame;
  if (snap_->settings.correction_max_error_nm > 0.0) {  // a block ends at the frame's end
    const std::uint64_t left = traj_.frame_samples() - traj_.frame_offset(tstate_);
    if (left > 0 && left < n) n = static_cast<std::size_t>(left);
  }
  const std::size_t got = traj_.fill(tstate_, {u_.data(), n}, {v_.data(), n}, {tags_.data(), n});
  if (tstate_.frame != frame) {
    status_.frame += tstate_.frame - frame;
    event(Event::Kind::kFrameDone);
    frame_ended_ = true;
  }
  const std::uint64_t t1 = stamp();
  stage(&StageTimes::trajectory_ns, t0, t1);
  map_targets(win_prev_, win_, off_prev_, off_, win_moving_, {u_.data(), got}, {v_.data(), got},
              {tx_.data(), got}, {ty_.data(), got});
  plane_drive(win_, snap_->settings.z_volts_per_nm, {u_.data(), got}, {v_.data(), got},
              {volts_[2].data(), got});
  stage(&StageTimes::window_ns, t1, stamp());
  if (got > 0) {
    status_.line = tags_[got - 1].line;
    status_.frame_progress = traj_.progress(tstate_);
  }
  return got;
}

void Renderer::render_correction(std::size_t n) {
  double u0 = 0, v0 = 0;
  traj_.start_point(&u0, &v0);
  fill_const({volts_[2].data(), n}, snap_->settings.z_volts_per_nm * win_.plane_at(u0, v0));
  for (std::size_t k = 0; k < n; ++k) {
    volts_[0][k] = corr_[0].next(hce_[0]);
    volts_[1][k] = corr_[1].next(hce_[1]);
  }
  target_ = {hce_[0].y_min(), hce_[1].y_min()};
  fill_const({tx_.data(), n}, target_.x);
  fill_const({ty_.data(), n}, target_.y);
  if (corr_[0].done() && corr_[1].done()) {
    memory_valid_ = true;
    if (move_pending_) {
      move_pending_ = false;
      start_move();
    } else {
      start_approach();
    }
  }
}

void Renderer::render_approach(std::size_t n) {
  double u0 = 0, v0 = 0;
  traj_.start_point(&u0, &v0);
  const AxisNm a = win_prev_.at(u0, v0), b = win_.at(u0, v0);
  const double inv = 1.0 / static_cast<double>(n);
  double f = approach_f_;
  for (std::size_t k = 0; k < n; ++k) {
    // The end point follows a slewing window and drift, like the scan that starts there.
    const double g = (k + 1) * inv;
    const double ex = g * (b.x + off_.x) + (1 - g) * (a.x + off_prev_.x);
    const double ey = g * (b.y + off_.y) + (1 - g) * (a.y + off_prev_.y);
    f = std::min(1.0, f + approach_step_);
    tx_[k] = approach_from_.x + f * (ex - approach_from_.x);
    ty_[k] = approach_from_.y + f * (ey - approach_from_.y);
  }
  approach_f_ = f;
  fill_const({volts_[2].data(), n}, snap_->settings.z_volts_per_nm * win_.plane_at(u0, v0));
}

// A play is taken only when idle (parked, no fault); the HCE memory is lost with it (the next
// scan's compulsory correction rebuilds it). The creep model is not reset: it follows the
// played drive as it follows every non-tracking drive (follow_creep), so it knows the history.
bool Renderer::start_play(PlayBuffer* p) {
  if (p == nullptr) return false;
  if (state_ != State::kIdle) {
    PlayStage::refuse(p, state_ == State::kFault);
    return false;
  }
  play_.begin(p, input_latency_ + 2 * static_cast<std::uint64_t>(cap_));
  memory_valid_ = false;
  resumable_ = false;
  move_pending_ = false;
  set_state(State::kCalibrating);
  return true;
}

// The played drive: X and Y as given (no window, drift, creep or HCE: the drive is the volts),
// Z at its park value (retracted), the targets held where they were.
void Renderer::render_play(std::size_t n) {
  const Limits& l = snap_->settings.limits;
  play_.fill(n, sample_, {out_[0], out_[1]},
             {slew_step_V(l.channel[0], fs_), slew_step_V(l.channel[1], fs_)}, volts_[0].data(),
             volts_[1].data());
  fill_const({volts_[2].data(), n}, l.channel[2].park_V);
  fill_const({tx_.data(), n}, target_.x);
  fill_const({ty_.data(), n}, target_.y);
}

void Renderer::render_move(std::size_t n) {
  move_->fill(&move_index_, {px_.data(), n}, {py_.data(), n});
  const WindowConfig& c = win_.config();
  for (std::size_t k = 0; k < n; ++k) {
    const AxisNm t = win_.axis_at_sample({px_[k], py_[k]});
    tx_[k] = t.x + off_.x;
    ty_[k] = t.y + off_.y;
    volts_[2][k] = snap_->settings.z_volts_per_nm * (c.plane_gx * px_[k] + c.plane_gy * py_[k]);
  }
}

// The targets and drives of one block in the state it began in; n shrinks only at a scan's end.
std::size_t Renderer::render_state(State rendering, std::size_t n, double* hce_clamps) {
  const Snapshot& s = *snap_;
  const std::uint64_t t0 = stamp();
  switch (rendering) {
    case State::kCorrecting:
      render_correction(n);  // ends by starting the approach or the move
      break;
    case State::kApproach:
      render_approach(n);
      drive_xy(n, hce_clamps);
      break;
    case State::kScanning:
      n = render_scan(n);
      drive_xy(n, hce_clamps);
      thermal_.scan_block({std::span<const double>{volts_[0].data(), n}, {volts_[1].data(), n}},
                          {std::span<const double>{hin_[0], n}, {hin_[1], n}}, {tags_.data(), n},
                          fs_ / static_cast<double>(traj_.frame_samples()));
      // The targets carry the mean of this block's offsets; less the user's, it corrects.
      sensor_drift_.scan_block(sample_, {tx_.data(), n}, {ty_.data(), n},
                               {0.5 * (off_prev_.x + off_.x) - drift_user_.x,
                                0.5 * (off_prev_.y + off_.y) - drift_user_.y},
                               {tags_.data(), n}, fs_);
      break;
    case State::kMoving:
      render_move(n);
      drive_xy(n, hce_clamps);
      break;
    case State::kCalibrating:
      render_play(n);
      break;
    case State::kPaused:
      hold(n, out_);
      break;
    case State::kIdle:
    case State::kParking:
    case State::kFault:
      hold(n, {s.settings.limits.channel[0].park_V, s.settings.limits.channel[1].park_V,
               s.settings.limits.channel[2].park_V});
      blend_ = s.settings.hce_enabled ? 1.0 : 0.0;
      break;
  }
  if (n > 0 && driving(rendering)) target_ = {tx_[n - 1], ty_[n - 1]};
  if (rendering == State::kCorrecting || rendering == State::kApproach)
    stage(&StageTimes::trajectory_ns, t0, stamp());
  return n;
}

// Holds the outputs at `volts` (the limits stage ramps them there) and the targets where they are.
void Renderer::hold(std::size_t n, const std::array<double, 3>& volts) {
  for (int c = 0; c < 3; ++c)
    fill_const({volts_[c].data(), n}, volts[c]);
  fill_const({tx_.data(), n}, target_.x);
  fill_const({ty_.data(), n}, target_.y);
}

// The state changes a block's end brings: the approach arrives, the move's last sample is out.
void Renderer::end_state(State rendering) {
  if (rendering == State::kApproach && approach_f_ >= 1.0) set_state(State::kScanning);
  if (rendering == State::kMoving && move_index_ > move_->total_samples())
    set_state(State::kPaused);
  if (rendering == State::kCalibrating && play_.finished()) {  // then to park, as scan.stop
    play_.finish(PlayOutcome::kDone);
    set_state(State::kParking);
  }
}

// The limits stage of the three channels; returns the samples clamped.
std::uint32_t Renderer::limit_outputs(std::size_t n) {
  const Snapshot& s = *snap_;
  const std::uint64_t t0 = stamp();
  out_before_ = out_;
  std::uint32_t clamped = 0;
  for (int c = 0; c < 3; ++c) {
    const LimitStats ls = limit_channel({volts_[c].data(), n}, lo_[c], hi_[c],
                                        slew_step_V(s.settings.limits.channel[c], fs_), &out_[c]);
    clamped += ls.clamped;
    status_.slew_limited_samples += ls.slew_limited;
  }
  status_.clamped_samples += clamped;
  stage(&StageTimes::limits_ns, t0, stamp());
  return clamped;
}

void Renderer::fill_block(std::size_t n, OutputBlock* block) const {
  block->first_sample = sample_;
  block->sample_rate_hz = fs_;
  for (int c = 0; c < 3; ++c)
    block->volts[c] = {volts_[c].data(), n};
  block->target_x_nm = {tx_.data(), n};
  block->target_y_nm = {ty_.data(), n};
  block->tags = {tags_.data(), n};
  block->amplifier_enable = enable_;
}

// The one writer of the status fields that mirror the renderer's state.
void Renderer::publish_status() {
  const Snapshot& s = *snap_;
  status_.settings_version = s.version;
  status_.samples = sample_;
  status_.state = state_;
  status_.fault = fault_;
  status_.amplifier_enable = enable_ && state_ != State::kIdle && state_ != State::kFault;
  status_.resumable = state_ == State::kPaused && resumable_;
  status_.hce_enabled = s.settings.hce_enabled && blend_ == 1.0;
  status_.hce_blend = static_cast<float>(blend_);
  status_.output_V = out_;
  status_.target_x_nm = target_.x;
  status_.target_y_nm = target_.y;
  status_.parked = at_park();
  status_.memory_valid = memory_valid_;
  status_.creep_nm = {creep_[0].creep(), creep_[1].creep()};
  status_.play_played = play_.played();
  status_.play_total = play_.total();
  status_.play_captured = play_.captured();
  status_.play_outcome = play_.outcome();
}

std::size_t Renderer::render(std::size_t n, OutputBlock* block) {
  n = std::min(n, cap_);
  const double dt = static_cast<double>(n) / fs_;
  update_limits(dt);
  update_window(dt);
  const State rendering = state_;
  // The trajectory tags every sample it renders; outside a scan no sample is a pixel.
  if (rendering != State::kScanning) std::fill_n(tags_.begin(), n, RasterTag{0, kNoPixel, 0});
  double hce_clamps = 0;
  n = render_state(rendering, n, &hce_clamps);
  end_state(rendering);
  if (rendering == State::kScanning && frame_ended_) frame_end(sample_ + n);
  // A parking block keeps the amplifier on unless it starts parked already.
  const bool parked_before = at_park();
  const std::uint32_t clamped = limit_outputs(n);
  follow_creep(rendering, n);
  if (rendering != State::kScanning) thermal_.idle();
  thermal_.step(static_cast<double>(n) / fs_);
  enable_ = state_ != State::kIdle && state_ != State::kFault &&
            !(state_ == State::kParking && parked_before);
  fill_block(n, block);
  sample_ += n;
  if (driving(rendering) && hce_clamps > 0) fault(Fault::kHceRange);
  if (moving_drive(rendering) && clamped > 0) fault(Fault::kLimit);
  if (state_ == State::kParking && at_park()) set_state(State::kIdle);
  publish_status();
  return n;
}

std::uint64_t Renderer::stamp() const {
  return setup_.stage_timing ? static_cast<std::uint64_t>(rt::now_ns()) : 0;
}

void Renderer::stage(std::uint32_t StageTimes::*field, std::uint64_t t0, std::uint64_t t1) {
  if (!setup_.stage_timing) return;
  const auto d = static_cast<std::uint32_t>(std::min<std::uint64_t>(t1 - t0, 0xFFFFFFFFu));
  status_.stage_last.*field = d;
  status_.stage_max.*field = std::max(status_.stage_max.*field, d);
}

}  // namespace spmscan::engine
