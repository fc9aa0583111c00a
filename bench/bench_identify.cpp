// bench_identify.cpp: creep identification and the calibration pipeline, on real data and the sim.
// Prints one JSON object per figure: the identified model's value beside a baseline of the same
// run.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>
#include "bench_figure.hpp"

#include "calib/calib_identify.hpp"
#include "fit/creep_fit.hpp"
#include "hce/creep.hpp"
#include "sim/piezo.hpp"

namespace {

using namespace spmscan;

constexpr double kRate = 10e3;  // samples per second of the simulated calibration run

using bench::must;
using bench::report;

struct Record {
  std::vector<double> x, y;
  double rate = 0.0;
  std::vector<CreepHold> holds;
};

// A pnzt steps-and-holds CSV: time_s, voltage_V, displacement_nm, voltage_corr_V (the drive).
Record load(const std::string& path) {
  Record r;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  double t0 = 0.0, t1 = 0.0;
  while (std::getline(in, line)) {
    double t, v, d, vc;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &v, &d, &vc) != 4) continue;
    if (r.x.empty()) t0 = t;
    t1 = t;
    r.x.push_back(vc);
    r.y.push_back(d);
  }
  if (r.x.size() < 100) {
    std::cerr << "bench_identify: cannot read " << path << "\n";
    std::exit(1);
  }
  r.rate = static_cast<double>(r.x.size() - 1) / (t1 - t0);
  r.holds = find_holds(r.x, r.rate, 1.0);
  return r;
}

// Prints mean and max hold prediction error of `fitted` beside no creep and the default law.
void report_prediction(const std::string& tag, const CreepParams& fitted_params, const Record& b,
                       const CreepFitOptions& o, const nlohmann::json& extra) {
  CreepParams f = fitted_params, d{};
  f.sample_rate_hz = d.sample_rate_hz = b.rate;
  const auto pf = must(predict_holds(&f, b.x, b.y, b.rate, b.holds, o), "predict fitted");
  const auto pd = must(predict_holds(&d, b.x, b.y, b.rate, b.holds, o), "predict default");
  const auto pn = must(predict_holds(nullptr, b.x, b.y, b.rate, b.holds, o), "predict none");
  const std::string unit = "% of range";
  report(tag + "_mean_error", pf.mean_percent, unit, pn.mean_percent, "no creep model", extra);
  report(tag + "_mean_error_vs_default", pf.mean_percent, unit, pd.mean_percent,
         "log law γ=0.015 default", extra);
  report(tag + "_max_error", pf.max_percent, unit, pn.max_percent, "no creep model", extra);
  report(tag + "_max_error_vs_default", pf.max_percent, unit, pd.max_percent,
         "log law γ=0.015 default", extra);
}

nlohmann::json law_json(const CreepFitResult& f) {
  return {{"law", creep_law_name(f.law)}, {"gamma_per_decade", f.log.params.gamma_per_decade},
          {"t0_s", f.log.params.t0_s},    {"modes", f.modes.params.modes},
          {"bic_log", f.log.bic},         {"bic_modes", f.modes.bic}};
}

// Fit the creep on steps-holds-10s, predict the holds of steps-holds-10s-15s: all holds, and
// the holds below the coercive field (|V| < 1 kV, README), each its own history.
void real_data(const std::string& dir) {
  const Record a = load(dir + "/steps-holds-10s.csv"), b = load(dir + "/steps-holds-10s-15s.csv");
  CreepFitOptions o;
  o.settle_s = 0.0;
  const auto f = must(fit_creep(a.x, a.y, a.rate, a.holds, o), "fit real creep");
  report_prediction("real_creep_holds_predict", f.params, b, o, law_json(f));
  auto below = [](Record r) {
    std::vector<CreepHold> keep;
    for (const auto& h : r.holds)
      if (std::abs(r.x[h.begin]) < 1000.0) keep.push_back(h);
    r.holds = keep;
    return r;
  };
  const Record as = below(a), bs = below(b);
  o.independent_holds = true;
  const auto fs = must(fit_creep(as.x, as.y, as.rate, as.holds, o), "fit real creep below Ec");
  report_prediction("real_creep_subcoercive_holds_predict", fs.params, bs, o, law_json(fs));
}

SimPiezo make_sim() {
  PiezoConfig c;
  c.sample_rate_Hz = kRate;
  c.noise.sigma_nm = 0.5;
  return must(SimPiezo::make(c), "sim");
}

std::vector<double> run(SimPiezo& sim, const CalibSequence& s) {
  sim.reset(0);
  std::vector<double> y;
  for (double v : s.drive) {
    sim.step(v);
    y.push_back(sim.sensor());
  }
  return y;
}

// Max |e(t) − e(10 ms)| of the TRUE displacement over a 5 s step to +300 nm from the bottom.
double step_residual(const CalibIdentification& id, const std::optional<CreepParams>& cp) {
  SimPiezo sim = make_sim();
  sim.reset(-1);
  HceAxis axis = must(HceAxis::make(must(Loop::make(id.loop.params), "loop"), id.hce), "hce");
  axis.reset(-1.0);
  std::optional<CreepModel> creep;
  if (cp) {
    creep = must(CreepModel::make(*cp), "creep");
    creep->reset(axis.y_min());
  }
  double e_ref = 0.0, worst = 0.0;
  for (int i = 0; i < static_cast<int>(5.0 * kRate); ++i) {
    const double y = axis.y_min() + std::min(1.0, i / 100.0) * (300.0 - axis.y_min());
    const double t = sim.step(axis.drive(creep ? creep->compensate(y) : y));
    if (i == 200) e_ref = t - 300.0;
    if (i > 200) worst = std::max(worst, std::abs(t - 300.0 - e_ref));
  }
  return worst;
}

// The calibration pipeline on the simulated piezo's sensor, judged by held-out holds and by the
// TRUE displacement of a compensated step.
void sim_pipeline() {
  SimPiezo sim = make_sim();
  const auto seq = must(calib_sequence({.sample_rate_hz = kRate}), "sequence");
  const auto y = run(sim, seq);
  const auto id = must(calib_identify(seq, y), "identify");
  // The loop fitted on the raw sensor record, for the deconvolution's figure.
  std::vector<double> lx, ly;
  for (const auto& s : seq.of_kind(CalibSegmentKind::kMajorLoop))
    for (std::size_t i = s.begin; i < s.end; i += 4)
      lx.push_back(seq.drive[i]), ly.push_back(y[i]);
  const auto raw = must(fit_loop(lx, ly), "raw loop");
  report("sim_calib_loop_mean_rel_error", id.mean_rel_percent, "%", raw.errors.mean_rel_percent,
         "loop fitted on the raw sensor (creep inside)");
  report("sim_calib_predicted_residual", id.predicted_residual_percent, "% of 2·by", 0.0, "none",
         {{"minor_split_exponent", id.hce.minor_split_exponent}});
  const auto other =
      must(calib_sequence({.sample_rate_hz = kRate}, {.hold_levels = {-0.7, 0.5, -0.2, 0.9, 0.1}}),
           "other sequence");
  Record b;
  b.x = other.drive;
  b.y = run(sim, other);
  b.rate = kRate;
  for (const auto& s : other.of_kind(CalibSegmentKind::kHold))
    b.holds.push_back({s.begin, s.end});
  report_prediction("sim_calib_creep_holds_predict", id.creep.params, b, {}, law_json(id.creep));
  const double ident = step_residual(id, id.creep.params);
  report("sim_calib_step_creep_residual_true", ident, "nm", step_residual(id, std::nullopt),
         "no creep feed-forward");
  report("sim_calib_step_creep_residual_true_vs_default", ident, "nm",
         step_residual(id, CreepParams{.sample_rate_hz = kRate}), "log law γ=0.015 default");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "../shared/data/pnzt";
  real_data(dir);
  sim_pipeline();
  return 0;
}
