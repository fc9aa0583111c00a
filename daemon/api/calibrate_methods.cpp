// calibrate_methods.cpp: calibrate.run (the request), calibrate.status and calibrate.cancel.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <optional>
#include <string>

#include "api/calibrate_job.hpp"
#include "api/handlers.hpp"
#include "codec/model_json.hpp"

namespace spmscan::api {

using nlohmann::json;

namespace {

constexpr const char* kAxisNames[2] = {"x", "y"};
// The sequence's steps stay this much below the slew limit (a ramp's rounding never exceeds it).
constexpr double kSlewMargin = 0.999;
// The rate the options are first checked at (calib_sequence's lowest: a short drive).
constexpr double kCoarseRateHz = 10.0;

// The engine: what the calibration plays through.
class EnginePlayer : public CalibPlayer {
 public:
  explicit EnginePlayer(engine::Engine& e) : engine_(e) {}
  Result<bool> start(std::shared_ptr<engine::PlayBuffer> play) override {
    return engine_.play_start(std::move(play));
  }
  void stop() override { (void)engine_.scan_stop(); }

 private:
  engine::Engine& engine_;
};

// "options.reversal_points[2]" (lib/calib's name) → "/options/reversal_points/2".
std::string options_pointer(const std::string& field) {
  std::string out = "/";
  for (const char ch : field) {
    if (ch == '.' || ch == '[') {
      out += '/';
    } else if (ch != ']') {
      out += ch;
    }
  }
  return out;
}

// The drive's limits of a calibration (all but the rate from the request).
struct DriveRequest {
  std::optional<double> saturation_V, slew_V_per_s;
};

std::vector<double> read_fractions(config::Fields& f, const std::string& key,
                                   std::vector<double> out) {
  const json* v = f.get(key);
  if (v == nullptr) return out;
  if (!v->is_array() || v->size() > 64) {
    config::refuse(f.path(key), *v, "an array of at most 64 numbers", "wrong type or length");
  }
  out.clear();
  for (std::size_t i = 0; i < v->size(); ++i) {
    const json& e = (*v)[i];
    if (!e.is_number()) config::refuse(f.path(key) + "/" + std::to_string(i), e, "a number");
    out.push_back(e.get<double>());
  }
  return out;
}

// The options object: calib_sequence's members (their bounds are lib/calib's, checked when the
// sequence is built) and the drive's saturation and slew.
CalibSequenceOptions read_options(config::Fields& params, DriveRequest& drive) {
  CalibSequenceOptions o;
  const json* j = params.object("options");
  if (j == nullptr) return o;
  config::Fields f(*j, params.path("options"));
  constexpr double kBig = std::numeric_limits<double>::max();
  constexpr int kInt = std::numeric_limits<int>::max();
  f.number("major_hz", o.major_hz, -kBig, kBig, "Hz");
  f.integer("settle_cycles", o.settle_cycles, -kInt, kInt);
  f.integer("recorded_cycles", o.recorded_cycles, -kInt, kInt);
  f.integer("minor_turns", o.minor_turns, -kInt, kInt);
  f.number("minor_decay", o.minor_decay, -kBig, kBig);
  o.reversal_points = read_fractions(f, "reversal_points", o.reversal_points);
  o.hold_levels = read_fractions(f, "hold_levels", o.hold_levels);
  f.number("hold_s", o.hold_s, -kBig, kBig, "s");
  f.number("rest_s", o.rest_s, -kBig, kBig, "s");
  for (const char* k : {"saturation_V", "slew_V_per_s"}) {
    if (!f.has(k)) continue;
    double v = 0;
    f.positive(k, v, kBig, k[1] == 'a' ? "V" : "V/s");
    (k[1] == 'a' ? drive.saturation_V : drive.slew_V_per_s) = v;
  }
  f.finish();
  return o;
}

std::array<bool, 2> read_axes(config::Fields& f) {
  const json* v = f.get("axes");
  if (v == nullptr) return {true, true};
  const std::string allowed = "a non-empty array of \"x\", \"y\", each once";
  if (!v->is_array() || v->empty() || v->size() > 2) config::refuse(f.path("axes"), *v, allowed);
  std::array<bool, 2> axes{false, false};
  for (std::size_t i = 0; i < v->size(); ++i) {
    const json& e = (*v)[i];
    const int a = e == "x" ? 0 : e == "y" ? 1 : -1;
    if (a < 0 || axes[static_cast<std::size_t>(a)]) {
      config::refuse(f.path("axes") + "/" + std::to_string(i), e, allowed);
    }
    axes[static_cast<std::size_t>(a)] = true;
  }
  return axes;
}

[[noreturn]] void refuse_length(double samples) {
  config::refuse("/options", json(std::round(samples)),
                 "at most " + std::to_string(kMaxCalibSamples) + " samples per axis",
                 "the sequence is too long: shorten hold_s, the cycles or the turns");
}

// Samples of calib_sequence's drive, estimated from its parts before it is built (so that a
// request for hours of holds is refused without allocating them): the rest, the holds, the
// major cycles and the triangle's and reversal curves' ramps at the major loop's mean speed.
double estimated_samples(const CalibSequenceOptions& o, double sat, double slew, double rate) {
  const double f = std::max(1e-4, std::min(o.major_hz, 0.99 * slew / (2.0 * M_PI * sat)));
  const auto levels = static_cast<double>(o.hold_levels.size());
  const auto reversals = static_cast<double>(o.reversal_points.size());
  const double cycles = std::max(0, o.settle_cycles) + std::max(0, o.recorded_cycles);
  const double ramps = (std::max(0, o.minor_turns) + 4.0 * reversals) / 2.0;
  return rate * (std::max(0.0, o.rest_s) + (levels + 1.0) * std::max(0.0, o.hold_s) +
                 (cycles + ramps) / f);
}

// One axis's sequence within the limits in force: saturation at most min(|min_V|, |max_V|)
// (its default), the slew at most the channel's (its default), starting from park.
CalibAxisPlan axis_plan(int axis, const engine::Limits& limits, const DriveRequest& d,
                        const CalibSequenceOptions& options, double rate) {
  const engine::ChannelLimits& ch = limits.channel[static_cast<std::size_t>(axis)];
  const double sat_max = std::min(std::abs(ch.min_V), std::abs(ch.max_V));
  const std::string name = kAxisNames[axis];
  if (d.saturation_V && *d.saturation_V > sat_max) {
    config::refuse("/options/saturation_V", *d.saturation_V,
                   "0 < saturation_V ≤ " + json(sat_max).dump() + " V (limits in force, " + name +
                       ": min(|min_V|, |max_V|))");
  }
  if (d.slew_V_per_s && *d.slew_V_per_s > ch.slew_V_per_s) {
    config::refuse("/options/slew_V_per_s", *d.slew_V_per_s,
                   "0 < slew_V_per_s ≤ " + json(ch.slew_V_per_s).dump() +
                       " V/s (limits in force, " + name + ")");
  }
  CalibLimits l;
  l.max_volts = d.saturation_V.value_or(sat_max);
  l.slew_v_per_s = kSlewMargin * d.slew_V_per_s.value_or(ch.slew_V_per_s);
  l.sample_rate_hz = rate;
  CalibSequenceOptions o = options;
  o.start_volts = ch.park_V;
  // lib/calib checks every value (its bounds' one home) before it allocates: first at its
  // lowest rate, a few samples, so that the length is judged only for valid values.
  CalibLimits coarse = l;
  coarse.sample_rate_hz = kCoarseRateHz;
  const double c = estimated_samples(o, l.max_volts, l.slew_v_per_s, coarse.sample_rate_hz);
  if (!(c <= 2.0 * kMaxCalibSamples)) refuse_length(c * rate / coarse.sample_rate_hz);
  auto seq = calib_sequence(coarse, o);
  if (seq) {
    const double estimate = estimated_samples(o, l.max_volts, l.slew_v_per_s, rate);
    if (!(estimate <= 2.0 * kMaxCalibSamples)) refuse_length(estimate);
    seq = calib_sequence(l, o);
  }
  if (!seq) {
    ParamError e = seq.error();
    if (e.field == "limits.max_volts" || e.field == "options.start_volts") {
      e.field = "/options/saturation_V";
      e.reason = "the park value " + json(ch.park_V).dump() + " V of " + name +
                 " must lie within ±saturation_V";
    } else if (e.field == "limits.slew_v_per_s") {
      e.field = "/options/slew_V_per_s";
    } else {
      e.field = options_pointer(e.field);
    }
    throw config::FieldError{e};
  }
  if (seq->drive.size() > kMaxCalibSamples) refuse_length(static_cast<double>(seq->drive.size()));
  const engine::ChannelLimits& other = limits.channel[static_cast<std::size_t>(1 - axis)];
  return {axis, std::move(seq.value()), other.park_V};
}

// May a calibration start now? The driver needs a sensor; the engine idle without a fault.
void check_can_start(const Context& c) {
  const DriverInfo& d = c.engine.driver_info();
  if (!d.has_position_sensor) {
    throw config::FieldError{ParamError{
        "/driver", d.name,
        "a driver with a position sensor (server.info driver.has_position_sensor)",
        "calibration needs a displacement sensor; without one, calibrate from images (the imaging "
        "issue, not yet available)"}};
  }
  const engine::Status s = c.engine.status();
  if (s.fault != engine::Fault::kNone) {
    throw config::FieldError{ParamError{"/", engine::fault_text(s.fault), "no latched fault",
                                        "fault.reset first", ErrorKind::kFault}};
  }
  if (s.state != engine::State::kIdle) {
    throw config::FieldError{ParamError{"/", engine::state_name(s.state), "idle",
                                        "stop the scan or move first", ErrorKind::kBusy}};
  }
}

// The save's hand-over to the request worker (persistence and config are the worker's).
struct SaveTicket {
  std::mutex mu;
  std::condition_variable cv;
  bool abandoned = false;
  std::optional<Result<bool>> result;
};

// Saves `p` as the saved profile `name` the way model.profiles save keeps them, replacing a
// saved one of that name whole (run on the worker).
Result<bool> save_profile(Context& c, const std::string& name, const config::ModelProfile& p) {
  if (c.config.profiles.count(name) != 0) {
    return ParamError{"/profile", name, "a name that is not a configured profile",
                      "a reload made it a configured profile meanwhile"};
  }
  json t = c.persistence.tunables();
  if (!t.contains("profiles") || !t["profiles"].is_object()) t["profiles"] = json::object();
  t["profiles"][name] = profile_json(p);
  return c.persistence.save(std::move(t));
}

CalibSave worker_save(rpc::Server& server, Context& c) {
  return [&server, &c](const std::string& name, const config::ModelProfile& p,
                       const std::atomic<bool>& stop) -> Result<bool> {
    auto ticket = std::make_shared<SaveTicket>();
    const bool posted = server.post_work([ticket, &c, name, p] {
      const std::lock_guard lock(ticket->mu);
      if (ticket->abandoned) return;
      ticket->result = save_profile(c, name, p);
      ticket->cv.notify_all();
    });
    if (!posted) {
      return ParamError{"/profile", name, "saved",
                        "the request worker's queue is full or stopped: not saved"};
    }
    std::unique_lock lock(ticket->mu);
    while (!ticket->result) {
      if (stop.load(std::memory_order_acquire)) {
        ticket->abandoned = true;
        return ParamError{"/profile", name, "saved", "cancelled before the save"};
      }
      ticket->cv.wait_for(lock, std::chrono::milliseconds(50));
    }
    return *ticket->result;
  };
}

json run(const json& params, Context& c, rpc::Server& server) {
  config::Fields f = params_of(params);
  const std::string name = read_profile_name(f, "profile");
  if (c.config.profiles.count(name) != 0) {
    config::refuse(f.path("profile"), name, "a name that is not a configured profile",
                   "configured profiles change only in the config file");
  }
  const std::array<bool, 2> axes = read_axes(f);
  DriveRequest drive;
  const CalibSequenceOptions options = read_options(f, drive);
  f.finish();
  const engine::Settings s = c.engine.settings();
  CalibPlan plan;
  plan.profile = name;
  plan.base = config::ModelProfile::of(s);
  plan.sample_rate_hz = c.engine.setup().sample_rate_hz;
  for (int a = 0; a < 2; ++a) {
    if (axes[static_cast<std::size_t>(a)]) {
      plan.axes.push_back(axis_plan(a, s.limits, drive, options, plan.sample_rate_hz));
    }
  }
  if (c.calib->busy()) {
    throw config::FieldError{ParamError{"/", "running", "no calibration running",
                                        "calibrate.cancel or wait for it", ErrorKind::kBusy}};
  }
  check_can_start(c);
  const std::size_t samples = plan.samples();
  const double duration = plan.duration_s();
  if (!c.calib->begin(std::move(plan), worker_save(server, c))) {
    throw config::FieldError{ParamError{"/", "running", "no calibration running",
                                        "calibrate.cancel or wait for it", ErrorKind::kBusy}};
  }
  return {{"started", true}, {"profile", name}, {"duration_s", duration}, {"samples", samples}};
}

}  // namespace

void register_calibrate(rpc::Server& server, Context& ctx) {
  if (!ctx.calib)
    ctx.calib = std::make_shared<CalibJob>(std::make_shared<EnginePlayer>(ctx.engine));
  // Validates and starts at once; the run plays and fits on the job's own thread.
  add(server, ctx, "calibrate.run",
      [&server](const json& params, Context& c) { return run(params, c, server); });
  // The control path: the job's status record and cancel flag only.
  add(
      server, ctx, "calibrate.status",
      [](const json& params, Context& c) {
        params_of(params).finish();
        return c.calib->status();
      },
      rpc::MethodClass::kControl);
  add(
      server, ctx, "calibrate.cancel",
      [](const json& params, Context& c) {
        params_of(params).finish();
        return json{{"cancelled", c.calib->cancel()}};
      },
      rpc::MethodClass::kControl);
}

}  // namespace spmscan::api
