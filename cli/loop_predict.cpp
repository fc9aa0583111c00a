// loop_predict.cpp: `spmscan loop predict` — the identified forward model run on a recorded drive.
#include <memory>
#include <optional>

#include "commands.hpp"
#include "hce/forward.hpp"
#include "model/loop.hpp"
#include "model/param_check.hpp"
#include "table.hpp"

namespace spmscan::cli {
namespace {

struct PredictOptions {
  std::string file;
  int x_col = 0;
  std::string start = "lower";
  std::string law = "scaled";
  double p = 1.0;
  std::vector<double> table_amplitude, table_ratio;
  CreepParams creep;
  CLI::Option* gamma_opt = nullptr;
  std::string out = "-";
};

// The minor-loop law of the flags, validated (the error names the flag).
HceOptions law_of(const PredictOptions& o) {
  HceOptions h{.minor_split_exponent = o.p};
  h.minor_loops = o.law == "congruent" ? MinorLoopLaw::kCongruent
                  : o.law == "table"   ? MinorLoopLaw::kTable
                                       : MinorLoopLaw::kScaled;
  if (h.minor_loops == MinorLoopLaw::kTable) {
    if (o.table_amplitude.empty() || o.table_amplitude.size() != o.table_ratio.size() ||
        o.table_amplitude.size() > MinorSplitTable::kMaxKnots) {
      throw UsageError(
          "--minor-law table needs --table-amplitude and --table-ratio, 1 … 8 values each, "
          "as many of one as of the other");
    }
    h.split_table.knots = static_cast<int>(o.table_amplitude.size());
    for (std::size_t k = 0; k < o.table_amplitude.size(); ++k) {
      h.split_table.amplitude[k] = o.table_amplitude[k];
      h.split_table.ratio[k] = o.table_ratio[k];
    }
  }
  if (auto ok = check_options(h); !ok) {
    const ParamError& e = ok.error();
    const std::string flag =
        e.field == "minor_split_exponent" ? "--p" : "--table-… (" + e.field + ")";
    throw UsageError("invalid option " + flag + " = " + e.value + ": allowed " + e.allowed);
  }
  return h;
}

std::string predict(const LoopSpec& spec, const PredictOptions& o) {
  const auto* params = std::get_if<LoopParams>(&spec);
  if (params == nullptr) {
    throw UsageError("spmscan loop predict takes a plain loop (the closed-form forward model)");
  }
  std::optional<CreepParams> creep;
  if (o.gamma_opt->count() > 0) creep = o.creep;
  auto made = HceForward::make(Loop::make(*params).value(), law_of(o), creep);
  if (!made) throw UsageError("cannot build the forward model: " + made.error().message());
  HceForward model = made.value();
  model.reset(o.start == "upper" ? 1.0 : -1.0);
  const Table t = read_table(o.file);
  int x_col = o.x_col != 0 ? o.x_col : t.named("x");
  if (x_col == 0) x_col = t.last_numeric(t.width() + 1);
  t.check_column(x_col, "--x-col");
  std::vector<std::size_t> rows(t.rows());
  for (std::size_t r = 0; r < rows.size(); ++r)
    rows[r] = r;
  const std::vector<double> x = t.values(x_col, rows);
  std::string s = "x_drive,y_predicted\n";
  s.reserve(s.size() + 32 * x.size());
  for (double v : x)
    s += check::num(v) + "," + check::num(model.step(v)) + "\n";
  return s;
}

}  // namespace

void add_loop_predict(CLI::App& loop, const LoopArgs& args) {
  auto o = std::make_shared<PredictOptions>();
  CLI::App* sub = loop.add_subcommand(
      "predict", "the displacement the identified model predicts for a recorded drive, as CSV");
  sub->fallthrough();
  sub->footer(
      "The forward model the HCE inverts (lib/hce/forward.hpp): the limit cycle, the minor-loop\n"
      "law with the HCE's turning-point memory (mirrored: turning points where the drive\n"
      "reverses; saturation wipes the history) and, with --creep-gamma, the logarithmic creep\n"
      "y = h + creep. The memory starts at a saturation point (--start). Judge a model on a\n"
      "record it was not fitted to: compare y_predicted with the measured displacement.\n"
      "\n"
      "Input: drives, one per line or in a column (as for `spmscan loop fit`); x = --x-col, else\n"
      "the column headed \"x\", else the last column of numbers. Output CSV: x_drive,y_predicted.\n"
      "\n"
      "Examples:\n"
      "  spmscan loop predict --params loop.json drive.csv > predicted.csv\n"
      "  spmscan loop predict --params loop.json --minor-law table --p 1.4 \\\n"
      "      --table-amplitude 0.1,0.3,0.8 --table-ratio 0.05,0.2,0.8 drive.csv");
  sub->add_option("file", o->file,
                  wrapped("recorded drive, one per line or in a column; - for stdin"))
      ->required()
      ->type_name("FILE");
  sub->add_option("--x-col", o->x_col,
                  wrapped("column (from 1) of the drive [default: headed \"x\", else the last "
                          "column of numbers]"))
      ->check(CLI::Range(1, 100000))
      ->type_name("N");
  sub->add_option("--start", o->start, wrapped("saturation point the memory is reset at"))
      ->check(CLI::IsMember({"lower", "upper"}))
      ->capture_default_str()
      ->type_name("POINT");
  sub->add_option("--minor-law", o->law,
                  wrapped("the minor-loop law: scaled (1995, a* = a·(bx*/bx)^p), congruent "
                          "(Masing) or table"))
      ->check(CLI::IsMember({"scaled", "congruent", "table"}))
      ->capture_default_str()
      ->type_name("LAW");
  sub->add_option("--p", o->p,
                  wrapped("p of the scaled law (and of the table law's reversal "
                          "curves), 0.5 … 4"))
      ->capture_default_str()
      ->type_name("P");
  sub->add_option("--table-amplitude", o->table_amplitude,
                  wrapped("the table law's knots bx*/bx, increasing in 0.001 … 1"))
      ->delimiter(',')
      ->type_name("R,…");
  sub->add_option("--table-ratio", o->table_ratio,
                  wrapped("the table law's split ratios a*/a at the knots, non-decreasing"))
      ->delimiter(',')
      ->type_name("Q,…");
  o->gamma_opt = sub->add_option("--creep-gamma", o->creep.gamma_per_decade,
                                 wrapped("creep: γ per decade, 0 … 0.2; off if omitted"))
                     ->type_name("G");
  sub->add_option("--creep-t0", o->creep.t0_s, "creep time scale t0 in s, 1e-4 … 10")
      ->capture_default_str()
      ->needs(o->gamma_opt)
      ->type_name("S");
  sub->add_option("--sample-rate-hz", o->creep.sample_rate_hz, "rate of the drive samples, Hz")
      ->capture_default_str()
      ->needs(o->gamma_opt)
      ->type_name("HZ");
  sub->add_option("--out,-o", o->out, "output file, '-' for stdout [default -]")->type_name("FILE");
  sub->callback([o, &args] {
    const GivenLoop g = args.one_loop("predict");
    write_output(o->out, predict(g.spec, *o));
  });
}

}  // namespace spmscan::cli
