// bench_predict.cpp: the identified forward model predicting measured loops it was not fitted to.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_figure.hpp"

#include "fit/fit.hpp"
#include "fit/minor_law.hpp"
#include "fit/minor_predict.hpp"
#include "hce/forward.hpp"

namespace {

using namespace spmscan;

using bench::must;
using bench::report;

// A pnzt record: time_s, voltage_V, displacement_nm, voltage_corr_V (x = the corrected voltage,
// y = −displacement: the loop then runs counter-clockwise, as the model has it).
struct Record {
  std::vector<double> x, y;
};

Record read_pnzt(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::cerr << "cannot read " << path << "\n";
    std::exit(1);
  }
  Record r;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string t, v, d, vc;
    std::getline(ss, t, ',');
    std::getline(ss, v, ',');
    std::getline(ss, d, ',');
    std::getline(ss, vc, ',');
    r.x.push_back(std::stod(vc));
    r.y.push_back(-std::stod(d));  // the tester counts contraction positive: y rises with x
  }
  return r;
}

// The record split at its first reversal (its largest drive): the rise before it starts from a
// state the record does not show (its displacement begins at 0), so it is driven as the history
// (warm-up) and only what follows — the descending branch and the ascending one — is scored.
struct Split {
  std::vector<double> warmup, x, y;
};

Split split_at_top(const Record& r) {
  const auto top = static_cast<std::size_t>(std::max_element(r.x.begin(), r.x.end()) - r.x.begin());
  Split s;
  s.warmup.assign(r.x.begin(), r.x.begin() + static_cast<std::ptrdiff_t>(top));
  s.x.assign(r.x.begin() + static_cast<std::ptrdiff_t>(top), r.x.end());
  s.y.assign(r.y.begin() + static_cast<std::ptrdiff_t>(top), r.y.end());
  return s;
}

// The laws fitted in-sample on the scored part (the best each law's shape can do on it).
MinorLawFit fit_in_sample(const LoopParams& loop, const Split& s, double offset) {
  std::vector<double> x = s.warmup, y(s.warmup.size(), 0.0);
  x.insert(x.end(), s.x.begin(), s.x.end());
  for (double v : s.y)
    y.push_back(v + offset);
  const MinorRecord rec{x, y, -1.0, false, s.warmup.size()};
  return must(fit_minor_law(loop, {&rec, 1}), "fit_minor_law on the 800 V loop");
}

double predict_800(const std::string& dir, const LoopParams& loop) {
  const Split s = split_at_top(read_pnzt(dir + "/loop-800V-1Hz.csv"));
  auto predict = [&](const HceOptions& o) {
    return must(prediction_error(loop, o, s.warmup, s.x, s.y), "prediction of the 800 V loop");
  };
  const PredictionError p1 = predict({});
  const PredictionError cg = predict({.minor_loops = MinorLoopLaw::kCongruent});
  const MinorLawFit f = fit_in_sample(loop, s, -p1.offset);
  const PredictionError pf = predict({.minor_split_exponent = f.exponent});
  const PredictionError tb = predict({.minor_split_exponent = f.table_exponent,
                                      .minor_loops = MinorLoopLaw::kTable,
                                      .split_table = f.table});
  const std::string base = "the 1995 scaled law, p = 1";
  const std::string pre = "real_pnzt_800V_from_1000V_";
  report(pre + "scaled_p1_mean_error", p1.mean_percent, "% of range", p1.mean_percent, base);
  report(pre + "scaled_p1_max_error", p1.max_percent, "% of range", p1.max_percent, base);
  report(pre + "congruent_mean_error", cg.mean_percent, "% of range", p1.mean_percent, base);
  report(pre + "congruent_max_error", cg.max_percent, "% of range", p1.max_percent, base);
  const nlohmann::json in_sample{{"note", "p fitted on this record (in-sample)"},
                                 {"p", f.exponent}};
  report(pre + "scaled_fitted_p_mean_error", pf.mean_percent, "% of range", p1.mean_percent, base,
         in_sample);
  report(pre + "scaled_fitted_p_max_error", pf.max_percent, "% of range", p1.max_percent, base,
         in_sample);
  const nlohmann::json tin{{"note", "table fitted on this record (in-sample)"},
                           {"p", f.table_exponent}};
  report(pre + "table_mean_error", tb.mean_percent, "% of range", p1.mean_percent, base, tin);
  report(pre + "table_max_error", tb.max_percent, "% of range", p1.max_percent, base, tin);
  return p1.mean_percent;
}

// The height (max − min displacement) of the scored part of a record and of its prediction.
void heights(const LoopParams& loop, const Split& s, double* measured, double* predicted) {
  const auto [lo, hi] = std::minmax_element(s.y.begin(), s.y.end());
  *measured = *hi - *lo;
  HceForward f = must(HceForward::make(Loop::make(loop).value()), "forward model");
  f.reset(-1.0);
  for (double w : s.warmup)
    f.step(w);
  double plo = 1e300, phi = -1e300;
  for (double x : s.x) {
    const double y = f.step(x);
    plo = std::min(plo, y);
    phi = std::max(phi, y);
  }
  *predicted = phi - plo;
}

// What the model cannot describe: the 800 V loop is taller than any loop inside the 1000 V one
// (a minor-loop law keeps it inside), and the 1200 / 1400 V loops switch the polarization.
void limits(const std::string& dir, const LoopParams& loop, double p1_800) {
  const Split s8 = split_at_top(read_pnzt(dir + "/loop-800V-1Hz.csv"));
  double h, hp;
  heights(loop, s8, &h, &hp);
  report("real_pnzt_800V_loop_height", h, "nm", hp, "its prediction from the 1000 V loop (p = 1)",
         {{"note", "a minor loop inside the 1000 V limit cycle cannot be this tall"}});
  for (const char* v : {"1200", "1400"}) {
    const Record r = read_pnzt(dir + "/loop-" + v + "V-1Hz.csv");
    const Split s = split_at_top(r);
    const auto e = must(prediction_error(loop, {}, s.warmup, s.x, s.y), "prediction");
    auto self = fit_loop(r.x, r.y);
    const std::string fit_note = self ? "fitted on itself the loop model misses it by a mean " +
                                            std::to_string(self.value().errors.mean_rel_percent) +
                                            " % (⟨δ⟩)"
                                      : "the loop fit refuses it: " + self.error().message();
    report(std::string("real_pnzt_") + v + "V_butterfly_predicted_mean_error", e.mean_percent,
           "% of range", p1_800, "the 800 V loop's (p = 1)",
           {{"note",
             "what the model cannot describe: the polarization switches (butterfly); " + fit_note},
            {"max_percent", e.max_percent}});
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "../shared/data/pnzt";
  const Record r1000 = read_pnzt(dir + "/loop-1000V-1Hz.csv");
  const FitResult f = must(fit_loop(r1000.x, r1000.y), "fit of the 1000 V loop");
  report("real_pnzt_1000V_fit_mean_rel_error", f.errors.mean_rel_percent, "%",
         f.errors.mean_rel_percent, "itself (the loop the laws start from)",
         {{"m", f.m}, {"n", f.n}});
  limits(dir, f.params, predict_800(dir, f.params));
  return 0;
}
