// bench_accuracy.cpp: compensation accuracy on the simulated piezo, and the fitter on real data.
// Prints one JSON object per figure: the compensated value beside its baseline of the same run.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "fit/fit.hpp"
#include "fit/minor_split.hpp"
#include "hce/axis.hpp"
#include "hce/creep.hpp"
#include "scan/raster.hpp"
#include "scan/window.hpp"
#include "sim/piezo.hpp"

namespace {

using namespace spmscan;

constexpr double kRate = 10e3;  // samples per second of the bench's simulated stream

void report(const std::string& name, double value, const std::string& unit, double baseline,
            const std::string& baseline_name, nlohmann::json extra = nlohmann::json::object()) {
  nlohmann::json j{{"name", name},
                   {"value", value},
                   {"unit", unit},
                   {"baseline", baseline},
                   {"baseline_name", baseline_name}};
  for (auto& [k, v] : extra.items())
    j[k] = v;
  std::cout << j.dump() << std::endl;
}

template <class T>
T must(Result<T> r, const char* what) {
  if (!r) {
    std::cerr << "bench: " << what << ": " << r.error().message() << "\n";
    std::exit(1);
  }
  return std::move(r.value());
}

// The simulated axis: every effect on ("full") or the rate-independent physics only.
PiezoConfig sim_config(bool full, std::uint64_t seed) {
  PiezoConfig c;
  c.sample_rate_Hz = kRate;
  c.noise.seed = seed;
  c.creep.enabled = full;
  c.drift.enabled = full;
  return c;
}

struct Identified {
  FitResult fit;        // the limit cycle
  MinorSplitFit split;  // the minor-loop split exponent
};

// Identification as a user would do it with a capacitive sensor: a 1 Hz ±300 V sine, two cycles
// recorded after two settling ones, fitted; then, from the bottom of the last cycle, ±100 V
// loops about −100 V, replayed through the HCE to find the split exponent p.
Identified identify(SimPiezo sim) {
  std::vector<double> v, y, mv, my;
  const int per_cycle = static_cast<int>(kRate);
  for (int i = 0; i < 4 * per_cycle; ++i) {
    const double volts = 300.0 * std::sin(2.0 * M_PI * i / per_cycle - M_PI / 2);
    sim.step(volts);
    if (i >= 2 * per_cycle && i % 4 == 0) {
      v.push_back(volts);
      y.push_back(sim.sensor());
    }
  }
  Identified id{must(fit_loop(v, y, {}), "fit of the simulated major loop"), {}};
  for (int i = 0; i < 3 * per_cycle + per_cycle / 2; ++i) {
    const double volts = i < per_cycle / 2
                             ? -300.0 + 100.0 * i / (per_cycle / 2)
                             : -100.0 + 100.0 * std::sin(2.0 * M_PI * i / per_cycle - M_PI / 2);
    sim.step(volts);
    if (i % 4 == 0) {
      mv.push_back(volts);
      my.push_back(sim.sensor());
    }
  }
  id.split = must(fit_minor_split_exponent(id.fit.params, mv, my), "split exponent");
  return id;
}

struct Residual {
  double rms_percent = 0, max_percent = 0;
};

// Renders two frames of the window through the compensator (or a linear drive) into the two
// simulated axes and measures true − intended on the image samples of the second frame.
Residual scan(const WindowConfig& wc, const FitResult& fx, const FitResult& fy, bool compensate,
              bool full, double p) {
  SimPiezo px = must(SimPiezo::make(sim_config(full, 11)), "sim x");
  SimPiezo py = must(SimPiezo::make(sim_config(full, 12)), "sim y");
  px.reset(0);
  py.reset(0);
  const Loop lx = must(Loop::make(fx.params), "loop x"), ly = must(Loop::make(fy.params), "loop y");
  const HceOptions opt{.minor_split_exponent = p};
  HceAxis hx = must(HceAxis::make(lx, opt), "hce x"), hy = must(HceAxis::make(ly, opt), "hce y");
  CreepModel cx = must(CreepModel::make({.sample_rate_hz = kRate}), "creep x");
  CreepModel cy = cx;
  const Window win = must(Window::make(wc), "window");
  const Raster raster = must(Raster::make({.pixels_per_line = 128,
                                           .lines = 64,
                                           .line_rate_hz = 2.0,
                                           .sample_rate_hz = kRate,
                                           .overscan = 0.05}),
                             "raster");
  auto linear = [](const LoopParams& p, double y) { return p.x0 + (y - p.y0) * p.bx / p.by; };
  auto drive = [&](double tx, double ty) {
    if (!compensate) {
      px.step(linear(fx.params, tx));
      py.step(linear(fy.params, ty));
      return;
    }
    const double hxv = full ? cx.compensate(tx) : tx;
    const double hyv = full ? cy.compensate(ty) : ty;
    px.step(hx.drive(hxv));
    py.step(hy.drive(hyv));
  };

  // Compulsory correction: both axes to their lower saturation point, held, memory re-initialized
  // there; then an approach along the ascending branches to the first sample of the frame.
  // The creep model runs through the correction too, fed with the displacement it causes
  // (roughly proportional to the drive on the way out), so the creep it starts is pending.
  const double sat_x = hx.inverse().saturation_drive(-1), sat_y = hy.inverse().saturation_drive(-1);
  cx.reset(0.0);
  cy.reset(0.0);
  for (int i = 0; i < static_cast<int>(0.5 * kRate); ++i) {
    const double k = std::min(1.0, i / (0.2 * kRate));
    px.step(k * sat_x);
    py.step(k * sat_y);
    cx.step(k * hx.y_min());
    cy.step(k * hy.y_min());
  }
  hx.reset(-1);
  hy.reset(-1);
  RasterState st;
  double u0, v0;
  RasterTag t0;
  RasterState peek = st;
  raster.fill(peek, {&u0, 1}, {&v0, 1}, {&t0, 1});
  const AxisNm first = win.at(u0, v0);
  const int approach = static_cast<int>(0.5 * kRate);
  for (int i = 1; i <= approach; ++i) {
    const double k = static_cast<double>(i) / approach;
    drive(hx.y_min() + k * (first.x - hx.y_min()), hy.y_min() + k * (first.y - hy.y_min()));
  }

  const std::size_t frame = raster.timing().frame_samples;
  std::vector<double> u(frame), v(frame);
  std::vector<RasterTag> tag(frame);
  double sum2 = 0, worst = 0;
  std::size_t count = 0;
  for (int f = 0; f < 2; ++f) {
    raster.fill(st, u, v, tag);
    for (std::size_t i = 0; i < frame; ++i) {
      const AxisNm target = win.at(u[i], v[i]);
      drive(target.x, target.y);
      if (f == 1 && (tag[i].flags & RasterFlag::kImage)) {
        const double ex = px.true_displacement() - target.x;
        const double ey = py.true_displacement() - target.y;
        const double e2 = ex * ex + ey * ey;
        sum2 += e2;
        worst = std::max(worst, std::sqrt(e2));
        ++count;
      }
    }
  }
  const double span = wc.size_x_nm;
  return {100.0 * std::sqrt(sum2 / count) / span, 100.0 * worst / span};
}

void compensation_figures(bool full) {
  const std::string tag = full ? "sim_all_effects" : "sim_hysteresis";
  const Identified ix = identify(must(SimPiezo::make(sim_config(full, 1)), "sim"));
  const Identified iy = identify(must(SimPiezo::make(sim_config(full, 2)), "sim"));
  const FitResult &fx = ix.fit, &fy = iy.fit;
  const double p = 0.5 * (ix.split.exponent + iy.split.exponent);
  report(tag + "_identified_mean_rel_error", fx.errors.mean_rel_percent, "%",
         fy.errors.mean_rel_percent, "same, y axis",
         {{"params_x", nlohmann::json{{"a", fx.params.a},
                                      {"bx", fx.params.bx},
                                      {"by", fx.params.by},
                                      {"m", fx.m},
                                      {"n", fx.n}}}});
  report(tag + "_minor_split_exponent", p, "", 1.0, "the 1995 rule",
         {{"rms_drive_V", ix.split.rms_drive}, {"rms_drive_1995_rule_V", ix.split.rms_drive_p1}});
  const double full_span = 2.0 * std::min(fx.params.by, fy.params.by);
  const double cx = fx.params.y0, cy = fy.params.y0;
  struct Case {
    const char* name;
    WindowConfig w;
  } cases[] = {
      {"full_range",
       {.size_x_nm = 0.9 * full_span,
        .size_y_nm = 0.9 * full_span,
        .centre_x_nm = cx,
        .centre_y_nm = cy}},
      {"window25_offset30",
       {.size_x_nm = 0.25 * full_span,
        .size_y_nm = 0.25 * full_span,
        .centre_x_nm = cx + 0.3 * full_span,
        .centre_y_nm = cy + 0.3 * full_span}},
      {"window25_offset30_rot30",
       {.size_x_nm = 0.25 * full_span,
        .size_y_nm = 0.25 * full_span,
        .centre_x_nm = cx + 0.3 * full_span,
        .centre_y_nm = cy + 0.3 * full_span,
        .rotation_rad = M_PI / 6}},
  };
  const std::string linear = "uncompensated (linear drive through the saturation points)";
  for (const Case& c : cases) {
    const Residual comp = scan(c.w, fx, fy, true, full, p);
    const Residual rule = scan(c.w, fx, fy, true, full, 1.0);
    const Residual lin = scan(c.w, fx, fy, false, full, 1.0);
    report(tag + "_" + c.name + "_residual_rms", comp.rms_percent, "% of span", lin.rms_percent,
           linear, {{"with_1995_minor_rule", rule.rms_percent}, {"minor_split_exponent", p}});
    report(tag + "_" + c.name + "_residual_max", comp.max_percent, "% of span", lin.max_percent,
           linear, {{"with_1995_minor_rule", rule.max_percent}, {"minor_split_exponent", p}});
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
  compensation_figures(false);
  compensation_figures(true);
  fit_figures(data);
  return 0;
}
