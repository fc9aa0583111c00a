// snapshot.cpp: validation of a whole Settings into a Snapshot, naming fields by settings path.
#include "engine/snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "model/loop.hpp"
#include "model/param_check.hpp"
#include "scan/raster.hpp"

namespace spmscan::engine {
namespace {

using check::bad;
using check::num;

constexpr const char* kChannelNames[2] = {"x", "y"};

// The error of a lib object, its field put under the settings path `prefix`.
ParamError under(std::string prefix, ParamError e) {
  e.field = prefix + "." + e.field;
  return e;
}

// One line of the trajectory in samples: the raster's forward line, else a frame per line.
std::uint32_t line_samples(const Trajectory& t) {
  const TrajectoryConfig& c = t.config();
  if (c.mode == ScanMode::kRaster || c.mode == ScanMode::kRasterIdle) {
    auto r = Raster::make(c.frame);
    if (r) return std::max<std::uint32_t>(1, r->timing().forward_samples);
  }
  const std::uint64_t per_line = t.frame_samples() / std::max(1, c.frame.lines);
  return static_cast<std::uint32_t>(std::clamp<std::uint64_t>(per_line, 1, 1u << 30));
}

// The compensator of axis i: the branch-table HCE of a family loop, else the closed-form one.
Result<HceAxis> build_axis(const Settings& s, int i) {
  const std::string at = "model.loops[" + std::to_string(i) + "]";
  const HceOptions& opt = s.hce[i];
  if (auto ok = check_options(opt); !ok) return under("model.hce", ok.error());
  Result<HceAxis> axis = ParamError{};
  if (s.families[i]) {
    auto curve = make_family(*s.families[i]);
    if (!curve) return under(at, curve.error());
    axis = HceAxis::make(*curve.value(), opt);
  } else {
    auto loop = Loop::make(s.loops[i]);
    if (!loop) return under(at, loop.error());
    axis = HceAxis::make(loop.value(), opt);
  }
  if (!axis) return under(at, axis.error());  // the options passed above
  return axis;
}

// The creep feed-forward of both axes at the engine's rate, at rest at 0 (the renderer puts it
// where the axis is); errors under "model.creep.x.…".
Result<bool> build_creep(const Settings& s, double rate_hz, Snapshot* snap) {
  for (int i = 0; i < 2; ++i) {
    if (!s.creep[i]) continue;
    const CreepSettings& c = *s.creep[i];
    CreepParams p;
    p.gamma_per_decade = c.gamma_per_decade;
    p.t0_s = c.t0_s;
    p.horizon_s = c.horizon_s;
    p.sample_rate_hz = rate_hz;
    auto m = CreepModel::make(p);
    if (!m) return under(std::string("model.creep.") + kChannelNames[i], m.error());
    CreepModel model = m.value();
    model.reset(0.0);
    snap->creep[i] = model;
  }
  return true;
}

// The self-heating estimate, when either axis has a heat coefficient; errors under "thermal.".
Result<bool> build_thermal(const Settings& s, Snapshot* snap) {
  auto th = ThermalModel::make(s.thermal);
  if (!th) return under("thermal", th.error());
  if (s.thermal.x.joule_per_v_nm > 0.0 || s.thermal.y.joule_per_v_nm > 0.0)
    snap->thermal = th.value();
  return true;
}

}  // namespace

bool same_trajectory(const TrajectoryConfig& a, const TrajectoryConfig& b) {
  return a == b;  // every member, the frame's included (defaulted operator==)
}

bool same_thermal(const ThermalConfig& a, const ThermalConfig& b) {
  auto same = [](const ThermalAxisConfig& p, const ThermalAxisConfig& q) {
    return p.joule_per_v_nm == q.joule_per_v_nm && p.resistance_k_per_w == q.resistance_k_per_w &&
           p.time_constant_s == q.time_constant_s && p.beta_per_k == q.beta_per_k &&
           p.length_m == q.length_m && p.direction == q.direction;
  };
  return a.ambient_k == b.ambient_k && same(a.x, b.x) && same(a.y, b.y);
}

bool same_drift(const UserDriftConfig& a, const UserDriftConfig& b) {
  return a == b;
}

Result<Snapshot> make_snapshot(const Settings& in, const EngineSetup& setup, const Limits& hard,
                               const Snapshot* previous) {
  Settings s = in;
  s.trajectory.frame.sample_rate_hz = setup.sample_rate_hz;
  s.correction.sample_rate_hz = setup.sample_rate_hz;

  auto traj = Trajectory::make(s.trajectory);
  if (!traj) return under("trajectory", traj.error());
  auto win = Window::make(s.window);
  if (!win) return under("window", win.error());
  if (!(std::abs(s.z_volts_per_nm) <= Settings::kMaxZVoltsPerNm))
    return bad("z_volts_per_nm", s.z_volts_per_nm, "−1000 … 1000 V/nm");

  std::array<Result<HceAxis>, 2> axes{ParamError{}, ParamError{}};
  const bool reuse = previous != nullptr && same_model(previous->settings, s);
  for (int i = 0; i < 2; ++i) {
    axes[i] = reuse ? Result<HceAxis>(previous->hce[i]) : build_axis(s, i);
    if (!axes[i]) return axes[i].error();
  }
  std::array<LinearGain, 2> linear{};
  for (int i = 0; i < 2; ++i) {
    const LoopParams& p = s.loops[i];
    linear[i] = {p.x0, p.y0, p.bx / p.by};
  }

  auto drift = UserDrift::make(s.drift);
  if (!drift) return under("drift", drift.error());
  if (auto sd = sensor_drift_check(s.drift_sensor); !sd) return under("drift.sensor", sd.error());
  if (auto r = check_limits(s.limits, hard); !r) return r.error();
  auto corr = CompulsoryCorrection::make(s.correction);
  if (!corr) return under("correction", corr.error());
  if (!(s.correction_max_error_nm >= 0.0 && s.correction_max_error_nm <= kMaxCorrectionErrorNm))
    return bad("correction.max_error_nm", s.correction_max_error_nm,
               "0 (off) … " + num(kMaxCorrectionErrorNm) + " nm");
  // The correction's ramp must pass the slew stage unchanged, or the memory would be reset
  // before the drive reached the saturation point.
  const double xy_slew =
      std::min(s.limits.channel[0].slew_V_per_s, s.limits.channel[1].slew_V_per_s);
  if (s.correction.slew_v_per_s > xy_slew) {
    return bad("correction.slew_v_per_s", s.correction.slew_v_per_s,
               "≤ " + num(xy_slew) + " V/s (limits.x and limits.y slew_V_per_s)");
  }

  // The window, overscan included, must lie in the compensable range of both loops; the drift
  // offset then saturates where the window would leave it.
  const Trajectory& t = traj.value();
  const AxisBox box = win->box(t.u_extent(), t.v_extent());
  const HceAxis& hx = axes[0].value();
  const HceAxis& hy = axes[1].value();
  const DriftLimitsConfig dl{hx.y_min(), hx.y_max(), hy.y_min(), hy.y_max(), 0.0};
  auto limiter = DriftLimiter::make(dl, box);
  if (!limiter) {
    ParamError e = limiter.error();  // kind kRange: the frame does not fit the loops
    const bool x_axis = DriftLimiter::axis_outside(dl, box) == 0;
    e.field = "frame";
    e.reason = std::string(x_axis ? "X" : "Y") +
               " targets leave the compensable range of model.loops[" + (x_axis ? "0" : "1") +
               "] (y0 ± by): shrink or move the window, or widen the loop";
    return e;
  }

  Snapshot snap{s,  t, win.value(), {hx, hy}, linear, drift.value(), limiter.value(), corr.value(),
                {}, {}};
  if (auto r = build_creep(s, setup.sample_rate_hz, &snap); !r) return r.error();
  if (auto r = build_thermal(s, &snap); !r) return r.error();
  snap.crossfade_samples = line_samples(t);
  return snap;
}

}  // namespace spmscan::engine
