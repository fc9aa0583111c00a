// bench_accuracy.cpp: compensation accuracy on the simulated piezo, and the fitter on real data.
// Prints one JSON object per figure: the compensated value beside its baseline of the same run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include <optional>
#include <sstream>
#include <string>
#include <vector>
#include "bench_figure.hpp"

#include "calib/calib_identify.hpp"
#include "calib/calib_sequence.hpp"
#include "family/family.hpp"
#include "fit/family_fit.hpp"
#include "fit/fit.hpp"
#include "fit/minor_split.hpp"
#include "hce/axis.hpp"
#include "hce/correction.hpp"
#include "hce/creep.hpp"
#include "scan/raster.hpp"
#include "scan/window.hpp"
#include "sim/piezo.hpp"

namespace {

using namespace spmscan;

constexpr double kRate = 10e3;  // samples per second of the bench's simulated stream

using bench::must;
using bench::report;

// The physics of a bench case: the rate-independent hysteresis with the sim's default sensor
// noise and mechanics (as before #12), every effect, or a play-dominated scanner.
enum class Physics { kHysteresis, kAllEffects, kPlay };

// A Prandtl–Ishlinskii play bank five times the Preisach part (tests/e2e/test_backlash_scan.cpp),
// the whole scaled back to the default ±300 V → ±955 nm: a backlash-dominated scanner.
PlayConfig play_bank() {
  const double s = 5.0, k = 4.0 / 3.0;
  return {{0.0, 65.0, 80.0, 95.0, 245.0, 260.0, 275.0},
          {s, s * k, s * k, s * k, -s * k, -s * k, -s * k}};
}

// The simulated axis `axis` (0 = x, 1 = y) of a case; seed picks its sensor noise.
PiezoConfig sim_config(Physics physics, int axis, std::uint64_t seed) {
  PiezoConfig c;
  c.sample_rate_Hz = kRate;
  c.noise.seed = seed;
  const bool all = physics == Physics::kAllEffects;
  c.creep.enabled = all;  // the sim's power law, 1.5 %/decade at t0 = 0.1 s
  c.drift.enabled = all;  // 0.05 nm/s
  c.self_heating.enabled = all;
  if (axis == 1) {  // the other side of the tube: expands the other way
    c.self_heating.tube_nm_per_K = -c.self_heating.tube_nm_per_K;
    c.self_heating.housing_nm_per_K = -c.self_heating.housing_nm_per_K;
  }
  if (all) {
    c.noise.bandwidth_Hz = 3e3;  // a capacitive sensor's front end
    c.noise.offset_nm = 1.0;
  }
  if (physics == Physics::kPlay) {
    c.creep.enabled = false;
    c.drift.enabled = false;
    c.play = play_bank();
    c = must(calibrate(c, 300.0, 955.0), "play-dominated scanner");
  }
  return c;
}

// What the controller records while it drives an identification sequence: the drive it sent
// and the sensor's reading, sample by sample (every 4th sample of a 10 kHz stream).
struct SensorRecord {
  std::vector<double> volts, sensor_nm;
};
struct IdentificationRecords {
  SensorRecord major;  // 1 Hz ±300 V sine, the last two of four cycles
  SensorRecord minor;  // from the bottom of it, ±100 V loops about −100 V
};

// Drives the identification sequences through `sim` and keeps only what its sensor reads.
IdentificationRecords record_identification(SimPiezo sim) {
  IdentificationRecords r;
  const int per_cycle = static_cast<int>(kRate);
  for (int i = 0; i < 4 * per_cycle; ++i) {
    const double volts = 300.0 * std::sin(2.0 * M_PI * i / per_cycle - M_PI / 2);
    sim.step(volts);
    if (i >= 2 * per_cycle && i % 4 == 0) {
      r.major.volts.push_back(volts);
      r.major.sensor_nm.push_back(sim.sensor());
    }
  }
  for (int i = 0; i < 3 * per_cycle + per_cycle / 2; ++i) {
    const double volts = i < per_cycle / 2
                             ? -300.0 + 100.0 * i / (per_cycle / 2)
                             : -100.0 + 100.0 * std::sin(2.0 * M_PI * i / per_cycle - M_PI / 2);
    sim.step(volts);
    if (i % 4 == 0) {
      r.minor.volts.push_back(volts);
      r.minor.sensor_nm.push_back(sim.sensor());
    }
  }
  return r;
}

// The user's choice of model to identify (never the sim's parameters).
struct IdentifyOptions {
  bool backlash = false;  // a "backlash_gain" loop with congruent minor loops, else Lapshin's
  bool creep = false;     // compensate creep with the default CreepModel (not yet identified)
};

// An axis's identified model: the limit cycle (in units drive/x_scale, displacement/y_scale),
// its minor-loop law, and creep.
struct Identified {
  std::shared_ptr<const FamilyCurve> family;  // the backlash_gain loop, or null
  FitResult fit;                              // Lapshin's loop (family null)
  MinorSplitFit split{1.0, 0.0, 0.0};         // p of the scaled law (Lapshin)
  HceOptions hce;
  double x_scale = 1.0, y_scale = 1.0;
  std::optional<CreepParams> creep;
  double error_per_open_span = 0.0;  // calibrate(): correction.error_per_open_span
  double predicted_percent = 0.0;    // calibrate(): the predicted residual
};

// The identification from sensor records only: today fit_loop + fit_minor_split_exponent and
// the default CreepModel (or fit_family's backlash_gain with the congruent law); the place
// where lib/calib's pipeline (creep) and the identified minor-loop law plug in.
Identified identify(const IdentificationRecords& r, const IdentifyOptions& o) {
  Identified id;
  if (o.creep) id.creep = CreepParams{.sample_rate_hz = kRate};
  if (o.backlash) {
    const double ys = *std::max_element(r.major.sensor_nm.begin(), r.major.sensor_nm.end());
    std::vector<double> xn, yn;
    for (std::size_t i = 0; i < r.major.volts.size(); ++i) {
      xn.push_back(r.major.volts[i] / 300.0);
      yn.push_back(r.major.sensor_nm[i] / ys);
    }
    const FamilyFitResult f = must(fit_family(xn, yn, FamilyFitOptions{}), "fit of the play loop");
    id.family = must(make_family(f.spec), "backlash_gain loop");
    id.fit.errors = f.errors;
    id.x_scale = 300.0;
    id.y_scale = ys;
    id.hce.minor_loops = MinorLoopLaw::kCongruent;
    return id;
  }
  id.fit = must(fit_loop(r.major.volts, r.major.sensor_nm, {}), "fit of the simulated major loop");
  id.split = must(fit_minor_split_exponent(id.fit.params, r.minor.volts, r.minor.sensor_nm),
                  "split exponent");
  id.hce.minor_split_exponent = id.split.exponent;
  return id;
}

// The calibration run (lib/calib): the tagged sequence driven through the sim at the bench's
// rate, its sensor read at every sample, identified by calib_identify (creep, deconvolved
// loop, minor-loop law chosen by the data) — what `calibrate.run` will do in the daemon.
Identified calibrate(SimPiezo sim) {
  const CalibSequence seq = must(calib_sequence({.sample_rate_hz = kRate}), "calibration sequence");
  std::vector<double> sensor;
  sensor.reserve(seq.drive.size());
  sim.reset_at(seq.drive[0]);  // at rest where the drive starts, as the sim driver opens
  for (double v : seq.drive) {
    sim.step(v);
    sensor.push_back(sim.sensor());
  }
  const CalibIdentification c = must(calib_identify(seq, sensor), "calibration");
  Identified id;
  id.fit = c.loop;
  id.split = c.minor;
  id.hce = c.hce;
  id.creep = c.creep.params;
  id.creep->sample_rate_hz = kRate;
  id.error_per_open_span = c.correction.error_per_open_span;
  id.predicted_percent = c.predicted_residual_percent;
  return id;
}

// One axis's drive: the HCE of the identified model (with its creep feed-forward), or the
// uncompensated linear drive through the identified saturation points.
class AxisDrive {
 public:
  AxisDrive(const Identified& id, const HceOptions& opt)
      : id_(id),
        hce_(id.family ? must(HceAxis::make(*id.family, opt), "hce")
                       : must(HceAxis::make(must(Loop::make(id.fit.params), "loop"), opt), "hce")) {
    if (id.creep) creep_ = must(CreepModel::make(*id.creep), "creep");
  }
  double lo_nm() const { return id_.y_scale * hce_.y_min(); }
  double lo_V() const { return id_.x_scale * hce_.inverse().saturation_drive(-1); }
  double hi_nm() const { return id_.y_scale * hce_.y_max(); }
  double hi_V() const { return id_.x_scale * hce_.inverse().saturation_drive(1); }
  HceAxis& hce() { return hce_; }
  void reset_creep(double h) {
    if (creep_) creep_->reset(h);
  }
  double h_of_linear(double volts) const {  // the displacement the linear gain gives a drive
    return lo_nm() + (volts - lo_V()) * (hi_nm() - lo_nm()) / (hi_V() - lo_V());
  }
  void creep_step(double y_nm) {
    if (creep_) creep_->step(y_nm);
  }
  double compensated(double y_nm) {
    const double h = creep_ ? creep_->compensate(y_nm) : y_nm;
    return id_.x_scale * hce_.drive(h / id_.y_scale);
  }
  double linear(double y_nm) const {
    return lo_V() + (y_nm - lo_nm()) * (hi_V() - lo_V()) / (hi_nm() - lo_nm());
  }

 private:
  const Identified& id_;
  HceAxis hce_;
  std::optional<CreepModel> creep_;
};

// true − intended over a frame's image samples, and what it is made of: a constant offset, a
// gain (e per axis regressed on the target about the window's centre) and the rest (the shape:
// minor loops, creep within the frame, noise).
struct Residual {
  double rms_percent = 0, max_percent = 0;
  double mean_x_nm = 0, mean_y_nm = 0;  // the constant part of true − intended over the frame
  double gain_x = 0, gain_y = 0;        // d(error)/d(target) per axis, fraction
  double shape_rms_percent = 0;         // RMS left after removing the offset and the gain
};

// Accumulates the errors of a frame for Residual.
class ResidualSum {
 public:
  void add(double tx, double ty, double ex, double ey) {
    axis_[0].add(tx, ex);
    axis_[1].add(ty, ey);
    sum2_ += ex * ex + ey * ey;
    worst_ = std::max(worst_, std::sqrt(ex * ex + ey * ey));
  }
  Residual result(double size_nm) const {
    const double n = axis_[0].n;
    Residual r{100.0 * std::sqrt(sum2_ / n) / size_nm,
               100.0 * worst_ / size_nm,
               axis_[0].mean_e(),
               axis_[1].mean_e(),
               axis_[0].gain(),
               axis_[1].gain()};
    r.shape_rms_percent = 100.0 * std::sqrt((axis_[0].rest2() + axis_[1].rest2()) / n) / size_nm;
    return r;
  }

 private:
  struct Axis {  // least squares e = mean + gain·(t − mean t)
    double n = 0, st = 0, se = 0, stt = 0, ste = 0, see = 0;
    void add(double t, double e) {
      n += 1;
      st += t;
      se += e;
      stt += t * t;
      ste += t * e;
      see += e * e;
    }
    double mean_e() const { return se / n; }
    double var_t() const { return stt - st * st / n; }
    double cov() const { return ste - st * se / n; }
    double gain() const { return var_t() > 0 ? cov() / var_t() : 0.0; }
    double rest2() const {  // Σ (e − fit)²
      const double vee = see - se * se / n;
      return std::max(0.0, vee - (var_t() > 0 ? cov() * cov() / var_t() : 0.0));
    }
  };
  Axis axis_[2];
  double sum2_ = 0, worst_ = 0;
};

Raster bench_raster() {
  return must(Raster::make({.pixels_per_line = 128,
                            .lines = 64,
                            .line_rate_hz = 2.0,
                            .sample_rate_hz = kRate,
                            .overscan = 0.05}),
              "raster");
}

// The engine's default approach speed (daemon/engine/settings.hpp limits.centre_slew_nm_s).
constexpr double kCentreSlewNmS = 1e4;

// The scan's start as spmscand renders it (daemon/engine/renderer.cpp): the creep model at rest
// where the park drive (0 V) puts the axis; the compulsory correction (lib/hce/correction, the
// engine's default slew and settle) ramps both axes to the lower saturation drive, the creep
// model following the displacement in proportion to the drive's progress, holds and resets the
// memory there; then the approach, straight in target space at the centre slew rate, through
// the creep inverse and the HCE to the frame's first sample.
void correct_and_approach(SimPiezo& px, SimPiezo& py, AxisDrive& dx, AxisDrive& dy,
                          const AxisNm& first, const std::function<void(double, double)>& drive) {
  const CorrectionParams cp{.sample_rate_hz = kRate};
  CompulsoryCorrection cx = must(CompulsoryCorrection::make(cp), "correction");
  CompulsoryCorrection cy = cx;
  const double hx0 = dx.h_of_linear(0.0), hy0 = dy.h_of_linear(0.0);
  dx.reset_creep(hx0);
  dy.reset_creep(hy0);
  cx.start(dx.hce(), 0.0, -1.0);
  cy.start(dy.hce(), 0.0, -1.0);
  while (!cx.done() || !cy.done()) {
    const double vx = cx.next(dx.hce()), vy = cy.next(dy.hce());
    px.step(vx);
    py.step(vy);
    dx.creep_step(hx0 + (vx / dx.lo_V()) * (dx.lo_nm() - hx0));
    dy.creep_step(hy0 + (vy / dy.lo_V()) * (dy.lo_nm() - hy0));
  }
  const double dist = std::max(std::abs(first.x - dx.lo_nm()), std::abs(first.y - dy.lo_nm()));
  const int approach = std::max(1, static_cast<int>(std::ceil(dist / kCentreSlewNmS * kRate)));
  for (int i = 1; i <= approach; ++i) {
    const double k = static_cast<double>(i) / approach;
    drive(dx.lo_nm() + k * (first.x - dx.lo_nm()), dy.lo_nm() + k * (first.y - dy.lo_nm()));
  }
}

// Renders `frames` consecutive frames of the window through the compensator (or the linear
// drive) into two fresh simulated axes and measures true − intended on each frame's image
// samples, in % of the window's size_x_nm.
std::vector<Residual> scan(const WindowConfig& wc, Physics physics, const Identified& ix,
                           const Identified& iy, bool compensate, double p, int frames) {
  SimPiezo px = must(SimPiezo::make(sim_config(physics, 0, 11)), "sim x");
  SimPiezo py = must(SimPiezo::make(sim_config(physics, 1, 12)), "sim y");
  px.reset(0);
  py.reset(0);
  HceOptions ox = ix.hce, oy = iy.hce;
  if (!ix.family && p > 0) ox.minor_split_exponent = oy.minor_split_exponent = p;
  AxisDrive dx(ix, ox), dy(iy, oy);
  const Window win = must(Window::make(wc), "window");
  const Raster raster = bench_raster();
  auto drive = [&](double tx, double ty) {
    px.step(compensate ? dx.compensated(tx) : dx.linear(tx));
    py.step(compensate ? dy.compensated(ty) : dy.linear(ty));
  };
  RasterState st;
  double u0, v0;
  RasterTag t0;
  RasterState peek = st;
  raster.fill(peek, {&u0, 1}, {&v0, 1}, {&t0, 1});
  correct_and_approach(px, py, dx, dy, win.at(u0, v0), drive);

  const std::size_t frame = raster.timing().frame_samples;
  std::vector<double> u(frame), v(frame);
  std::vector<RasterTag> tag(frame);
  std::vector<Residual> out;
  for (int f = 0; f < frames; ++f) {
    ResidualSum sum;
    raster.fill(st, u, v, tag);
    for (std::size_t i = 0; i < frame; ++i) {
      const AxisNm target = win.at(u[i], v[i]);
      drive(target.x, target.y);
      if (tag[i].flags & RasterFlag::kImage) {
        sum.add(target.x, target.y, px.true_displacement() - target.x,
                py.true_displacement() - target.y);
      }
    }
    out.push_back(sum.result(wc.size_x_nm));
  }
  return out;
}

// The cases of #12's Targets, fixed in nanometres on the default scanner (±300 V → ±955 nm).
struct Case {
  const char* name;
  WindowConfig w;
};
const Case kCases[] = {
    {"full_range", {.size_x_nm = 1720, .size_y_nm = 1720, .centre_x_nm = 0, .centre_y_nm = 0}},
    {"window25_offset30",
     {.size_x_nm = 477, .size_y_nm = 477, .centre_x_nm = 572, .centre_y_nm = 572}},
    {"window25_offset30_rot30",
     {.size_x_nm = 477,
      .size_y_nm = 477,
      .centre_x_nm = 572,
      .centre_y_nm = 572,
      .rotation_rad = M_PI / 6}},
};
constexpr int kFrames = 10;

// What a residual is made of (Residual), and how its offset grew from frame 2 to `last`.
nlohmann::json parts(const Residual& r, const Residual& last) {
  return {{"offset_xy_nm", {r.mean_x_nm, r.mean_y_nm}},
          {"gain_xy", {r.gain_x, r.gain_y}},
          {"shape_rms", r.shape_rms_percent},
          {"offset_growth_to_frame10_xy_nm",
           {last.mean_x_nm - r.mean_x_nm, last.mean_y_nm - r.mean_y_nm}}};
}

void identification_figures(const std::string& tag, const Identified& ix, const Identified& iy,
                            double p) {
  nlohmann::json params = nlohmann::json::object();
  if (!ix.family) {
    params = {{"a", ix.fit.params.a},
              {"bx", ix.fit.params.bx},
              {"by", ix.fit.params.by},
              {"m", ix.fit.m},
              {"n", ix.fit.n}};
  }
  report(tag + "_identified_mean_rel_error", ix.fit.errors.mean_rel_percent, "%",
         iy.fit.errors.mean_rel_percent, "same, y axis", {{"params_x", params}});
  if (!ix.family) {
    report(tag + "_minor_split_exponent", p, "", 1.0, "the 1995 rule",
           {{"rms_drive_V", ix.split.rms_drive}, {"rms_drive_1995_rule_V", ix.split.rms_drive_p1}});
  }
}

// The cases with every parameter from the calibration run (calibrate()): creep law, deconvolved
// loop and the minor-loop law the data chose, per axis — #12's Targets under `tag`.
void calibrated_figures(Physics physics, const std::string& tag) {
  auto sim = [&](int axis, std::uint64_t seed) {
    return must(SimPiezo::make(sim_config(physics, axis, seed)), "sim");
  };
  Identified ix = calibrate(sim(0, 1)), iy = calibrate(sim(1, 2));
  if (physics != Physics::kAllEffects) ix.creep = iy.creep = std::nullopt;  // none to compensate
  const nlohmann::json model = {{"minor_law_x", static_cast<int>(ix.hce.minor_loops)},
                                {"minor_p_x", ix.hce.minor_split_exponent},
                                {"creep_gamma_x", ix.creep ? ix.creep->gamma_per_decade : 0.0},
                                {"loop_mean_rel_error_x", ix.fit.errors.mean_rel_percent}};
  report(tag + "_calibration_error_per_open_span", ix.error_per_open_span, "nm/nm",
         iy.error_per_open_span, "same, y axis (CorrectionParams default 0.01)");
  report(tag + "_calibration_predicted_residual", ix.predicted_percent, "% of 2·by",
         iy.predicted_percent, "same, y axis", model);
  const std::string linear = "uncompensated (linear drive through the saturation points)";
  for (const Case& c : kCases) {
    if (physics == Physics::kPlay && std::string(c.name) == "full_range") continue;
    const auto comp = scan(c.w, physics, ix, iy, true, -1.0, kFrames);
    const auto lin = scan(c.w, physics, ix, iy, false, 1.0, kFrames);
    const int last = kFrames - 1;
    const std::string name = tag + "_" + c.name;
    report(name + "_residual_rms", comp[1].rms_percent, "% of span", lin[1].rms_percent, linear,
           {{"parts", parts(comp[1], comp[last])}});
    report(name + "_residual_max", comp[1].max_percent, "% of span", lin[1].max_percent, linear);
    report(name + "_frame10_residual_rms", comp[last].rms_percent, "% of span",
           lin[last].rms_percent, linear, {{"parts", parts(comp[last], comp[last])}});
    report(name + "_frame10_residual_max", comp[last].max_percent, "% of span",
           lin[last].max_percent, linear);
  }
}

void compensation_figures(Physics physics) {
  // All effects through the 1 Hz loop fit and the default creep law (before the calibration
  // run): what calibrating buys. The Targets' names are calibrated_figures'.
  const std::string tag = physics == Physics::kHysteresis   ? "sim_hysteresis"
                          : physics == Physics::kAllEffects ? "sim_all_effects_uncalibrated"
                                                            : "sim_play_fitted_family";
  const IdentifyOptions o{.backlash = physics == Physics::kPlay,
                          .creep = physics == Physics::kAllEffects};
  auto sim = [&](int axis, std::uint64_t seed) {
    return must(SimPiezo::make(sim_config(physics, axis, seed)), "sim");
  };
  const Identified ix = identify(record_identification(sim(0, 1)), o);
  const Identified iy = identify(record_identification(sim(1, 2)), o);
  const double p = 0.5 * (ix.split.exponent + iy.split.exponent);
  identification_figures(tag, ix, iy, p);
  const std::string linear = "uncompensated (linear drive through the saturation points)";
  for (const Case& c : kCases) {
    if (physics == Physics::kPlay && std::string(c.name) == "full_range") continue;
    const auto comp = scan(c.w, physics, ix, iy, true, p, kFrames);
    const auto lin = scan(c.w, physics, ix, iy, false, 1.0, kFrames);
    auto offset = [](const Residual& r) { return nlohmann::json{r.mean_x_nm, r.mean_y_nm}; };
    nlohmann::json extra = {{"mean_error_xy_nm", offset(comp[1])},
                            {"baseline_mean_error_xy_nm", offset(lin[1])}};
    nlohmann::json extra_max = nlohmann::json::object();
    if (!ix.family) {
      const auto rule = scan(c.w, physics, ix, iy, true, 1.0, 2);
      extra["with_1995_minor_rule"] = rule[1].rms_percent;
      extra["minor_split_exponent"] = p;
      extra_max = {{"with_1995_minor_rule", rule[1].max_percent}, {"minor_split_exponent", p}};
    }
    const std::string name = tag + "_" + c.name;
    report(name + "_residual_rms", comp[1].rms_percent, "% of span", lin[1].rms_percent, linear,
           extra);
    report(name + "_residual_max", comp[1].max_percent, "% of span", lin[1].max_percent, linear,
           extra_max);
    const int last = kFrames - 1;
    report(name + "_frame10_residual_rms", comp[last].rms_percent, "% of span",
           lin[last].rms_percent, linear,
           {{"mean_error_xy_nm", offset(comp[last])},
            {"baseline_mean_error_xy_nm", offset(lin[last])}});
    report(name + "_frame10_residual_max", comp[last].max_percent, "% of span",
           lin[last].max_percent, linear);
  }
}

// The real loop of ../shared/data: time, displacement (µm), voltage columns.
bool read_real(const std::string& path, double t_from, double t_to, std::vector<double>& v,
               std::vector<double>& y) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c0, ct, cy, cv;
    std::getline(ss, c0, ',');
    std::getline(ss, ct, ',');
    std::getline(ss, cy, ',');
    std::getline(ss, cv, ',');
    const double t = std::stod(ct);
    if (t < t_from || t > t_to) continue;
    v.push_back(std::stod(cv));
    y.push_back(1000.0 * std::stod(cy));  // µm → nm
  }
  return true;
}

double median_ms(const std::vector<double>& v, const std::vector<double>& y, const FitOptions& o,
                 FitResult* out) {
  std::vector<double> t;
  for (int r = 0; r < 5; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    *out = must(fit_loop(v, y, o), "fit of the real loop");
    t.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void fit_figures(const std::string& path) {
  for (const auto& [name, t_to] : {std::pair{"one_cycle", 4.356}, std::pair{"six_cycles", 9.356}}) {
    const std::string label = std::string("real_loop_") + name;
    std::vector<double> v, y;
    if (!read_real(path, 3.356, t_to, v, y)) {
      std::cerr << "bench: cannot read " << path << "\n";
      std::exit(1);
    }
    // Thin to at most 5000 points: the size the fit-time target is stated for.
    std::vector<double> vs, ys;
    const std::size_t step = std::max<std::size_t>(1, v.size() / 5000);
    for (std::size_t i = 0; i < v.size(); i += step) {
      vs.push_back(v[i]);
      ys.push_back(y[i]);
    }
    FitResult improved, classic, searched;
    FitOptions fixed;
    fixed.m = 3;
    fixed.n = 1;
    FitOptions fixed_1995 = fixed;
    fixed_1995.model = FitModel::k1995;
    const double ms_fixed = median_ms(vs, ys, fixed, &improved);
    const double ms_1995 = median_ms(vs, ys, fixed_1995, &classic);
    const double ms_search = median_ms(vs, ys, FitOptions{}, &searched);
    report(label + "_mean_rel_error_improved", improved.errors.mean_rel_percent, "%",
           classic.errors.mean_rel_percent, "1995 model, same m, n", {{"points", vs.size()}});
    report(label + "_mean_rel_error_search", searched.errors.mean_rel_percent, "%",
           classic.errors.mean_rel_percent, "1995 model, m = 3, n = 1",
           {{"m", searched.m}, {"n", searched.n}});
    report(label + "_fit_time_fixed_mn", ms_fixed, "ms", ms_1995,
           "1995 model fit, same points (median of 5)", {{"points", vs.size()}});
    report(label + "_fit_time_search", ms_search, "ms", ms_fixed, "fixed m, n (median of 5)",
           {{"points", vs.size()}});
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = "../shared/data/piezo-150V-1Hz.csv";
  if (argc > 1) data = argv[1];
  // An optional second argument runs only the groups whose tag starts with it.
  const std::string only = argc > 2 ? argv[2] : "";
  auto want = [&](const std::string& tag) { return tag.rfind(only, 0) == 0; };
  if (want("sim_hysteresis")) compensation_figures(Physics::kHysteresis);
  if (want("sim_hysteresis_calibrated"))
    calibrated_figures(Physics::kHysteresis, "sim_hysteresis_calibrated");
  if (want("sim_all_effects")) calibrated_figures(Physics::kAllEffects, "sim_all_effects");
  if (want("sim_all_effects_uncalibrated")) compensation_figures(Physics::kAllEffects);
  if (want("sim_play")) calibrated_figures(Physics::kPlay, "sim_play");
  if (want("sim_play_fitted_family")) compensation_figures(Physics::kPlay);
  if (want("real_loop")) fit_figures(data);
  return 0;
}
