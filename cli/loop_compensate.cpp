// loop_compensate.cpp: `spmscan loop compensate` — drive voltages for a trajectory through the HCE.
#include <cmath>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "hce/axis.hpp"
#include "hce/creep.hpp"
#include "model/loop.hpp"
#include "model/param_check.hpp"
#include "table.hpp"

namespace spmscan::cli {
namespace {

// Steps of the time column may differ from their mean by this fraction (creep needs a rate).
constexpr double kEvenSpacing = 0.01;

struct CompensateOptions {
  std::string file;
  int y_col = 0, t_col = 0;
  std::string start = "lower";
  CreepParams creep;
  CLI::Option* gamma_opt = nullptr;
  CLI::Option* rate_opt = nullptr;
  std::string out = "-";
};

const char* status_name(HceStatus s) {
  switch (s) {
    case HceStatus::kOk:
      return "ok";
    case HceStatus::kClampedLow:
      return "clamped_low";
    case HceStatus::kClampedHigh:
      return "clamped_high";
  }
  return "?";
}

// The sample rate of an evenly spaced time column, in Hz (t in seconds).
double rate_of(const Table& t, int col, const std::vector<double>& times) {
  if (times.size() < 2) {
    throw UsageError("--t-col " + std::to_string(col) +
                     ": one sample gives no sample rate; give "
                     "--sample-rate-hz");
  }
  const double mean = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
  for (std::size_t i = 1; i < times.size(); ++i) {
    const double dt = times[i] - times[i - 1];
    if (!(mean > 0.0) || std::abs(dt - mean) > kEvenSpacing * mean) {
      throw UsageError(t.where(i) + ", column " + std::to_string(col) + ": time step " +
                       check::num(dt) + " s differs from the mean step " + check::num(mean) +
                       " s by more than 1 %: creep feed-forward needs evenly spaced samples "
                       "(or give --sample-rate-hz)");
    }
  }
  return 1.0 / mean;
}

// CreepModel names its fields; say which flag set them.
std::string creep_error(const ParamError& e) {
  const std::string flag = e.field == "gamma_per_decade" ? "--creep-gamma"
                           : e.field == "t0_s"           ? "--creep-t0"
                           : e.field == "horizon_s"      ? "--creep-horizon"
                           : e.field == "sample_rate_hz" ? "--sample-rate-hz"
                                                         : e.field;
  return "invalid option " + flag + " = " + e.value + ": allowed " + e.allowed +
         (e.reason.empty() ? "" : " (" + e.reason + ")");
}

// The HCE of a plain loop (closed-form inverse) or of a family loop (HceAxis picks the closed
// form for a smooth one, a branch table otherwise).
HceAxis hce_of(const LoopSpec& spec) {
  Result<HceAxis> made = ParamError{};
  if (const auto* p = std::get_if<LoopParams>(&spec)) {
    made = HceAxis::make(Loop::make(*p).value());  // validated by the schema
  } else if (const auto* f = std::get_if<FamilySpec>(&spec)) {
    const auto curve = make_family(*f);
    if (!curve) throw UsageError(invalid_parameter_message(curve.error()));
    made = HceAxis::make(*curve.value());
  } else {
    throw UsageError(
        "spmscan loop compensate takes a plain or family loop: the HCE cannot invert a "
        "composite loop (2020:27)");
  }
  if (!made) throw UsageError("the HCE cannot invert this loop: " + made.error().message());
  return made.value();
}

std::string compensate(HceAxis axis, const CompensateOptions& o) {
  const Table t = read_table(o.file);
  int y_col = o.y_col != 0 ? o.y_col : t.named("y");
  if (y_col == 0) y_col = t.last_numeric(t.width() + 1);
  t.check_column(y_col, "--y-col");
  std::vector<std::size_t> rows(t.rows());
  for (std::size_t r = 0; r < rows.size(); ++r)
    rows[r] = r;
  const std::vector<double> y = t.values(y_col, rows);
  std::vector<double> times;
  if (o.t_col != 0) {
    t.check_column(o.t_col, "--t-col");
    times = t.values(o.t_col, rows);
  }

  const double at = o.start == "upper" ? 1.0 : -1.0;
  axis.reset(at);
  std::optional<CreepModel> creep;
  if (o.gamma_opt->count() > 0) {
    CreepParams cp = o.creep;
    if (o.rate_opt->count() == 0) {
      if (o.t_col == 0) {
        throw UsageError(
            "--creep-gamma needs the sample rate: give --sample-rate-hz or a time "
            "column (--t-col)");
      }
      cp.sample_rate_hz = rate_of(t, o.t_col, times);
    }
    auto c = CreepModel::make(cp);
    if (!c) throw UsageError(creep_error(c.error()));
    creep = c.value();
    creep->reset(at > 0.0 ? axis.y_max() : axis.y_min());  // at rest at the saturation point
  }

  std::string s = o.t_col != 0 ? "t_s,y_target,x_drive,status\n" : "y_target,x_drive,status\n";
  s.reserve(s.size() + 48 * y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double h = creep ? creep->compensate(y[i]) : y[i];
    HceStatus st = HceStatus::kOk;
    const double x = axis.drive(h, &st);
    if (o.t_col != 0) s += check::num(times[i]) + ",";
    s += check::num(y[i]) + "," + check::num(x) + "," + status_name(st) + "\n";
  }
  return s;
}

}  // namespace

void add_loop_compensate(CLI::App& loop, const LoopArgs& args) {
  auto o = std::make_shared<CompensateOptions>();
  CLI::App* sub = loop.add_subcommand(
      "compensate", "drive voltages that make the scanner follow a trajectory (the HCE), as CSV");
  sub->fallthrough();
  sub->footer(
      "The hysteresis compensation element (1995 §III): each desired displacement y is inverted\n"
      "in closed form (1995:8, with the phase shifts of 2020:13) on the branch the minor-loop\n"
      "memory says it lies on (1995 Fig. 2: turning points scale the limit cycle, saturation\n"
      "wipes the history). The memory starts at a saturation point: drive the scanner there\n"
      "first (compulsory correction) and give --start. Targets beyond y0 ± by get the drive of\n"
      "the saturation point and status clamped_low or clamped_high.\n"
      "\n"
      "Input: one target per line, or columns as for `spmscan loop fit` (comma-, semicolon- or\n"
      "whitespace-separated; # comments and header lines skipped); y = --y-col, else the column\n"
      "headed \"y\", else the last column of numbers. Output CSV: y_target,x_drive,status (ok,\n"
      "clamped_low, clamped_high), with t_s first when --t-col is given; one row per target.\n"
      "With --creep-gamma the targets first pass through the feed-forward inverse of the\n"
      "logarithmic creep law y = h·(1 + γ·log10(1 + t/t0)) over all past steps, which is reset\n"
      "at rest at the starting saturation point. Refused: Crescent loops (even n), whose drive\n"
      "is not unique, Bat loops (y_abs, even y_power), composite loops, double and triple\n"
      "loops; any other family (--family NAME, or a \"family\" object) is inverted by a\n"
      "branch table.\n"
      "\n"
      "Examples:\n"
      "  spmscan loop fit data.csv --params-out loop.json > fit.json\n"
      "  spmscan loop compensate --params loop.json path.txt > drive.csv\n"
      "  spmscan loop compensate --a 32.6 --bx 300 --by 955 --m 3 --n 1 scan.csv --y-col 2 \\\n"
      "      --t-col 1 --creep-gamma 0.015 --creep-t0 0.1 -o drive.csv");
  sub->add_option("file", o->file,
                  wrapped("trajectory: desired displacements, one per line or in a column; - "
                          "for stdin"))
      ->required()
      ->type_name("FILE");
  sub->add_option("--y-col", o->y_col,
                  wrapped("column (from 1) of the desired displacement [default: headed \"y\", "
                          "else the last column of numbers]"))
      ->check(CLI::Range(1, 100000))
      ->type_name("N");
  sub->add_option("--t-col", o->t_col,
                  wrapped("column of the time in s: copied to the output (t_s) and, without "
                          "--sample-rate-hz, the creep sample rate (evenly spaced)"))
      ->check(CLI::Range(1, 100000))
      ->type_name("N");
  sub->add_option("--start", o->start,
                  wrapped("saturation point the memory is reset at: lower (y0 − by, the next "
                          "move ascends) or upper (y0 + by)"))
      ->check(CLI::IsMember({"lower", "upper"}))
      ->capture_default_str()
      ->type_name("POINT");
  o->gamma_opt = sub->add_option("--creep-gamma", o->creep.gamma_per_decade,
                                 wrapped("creep feed-forward: γ, relative growth per decade of "
                                         "time, 0 … 0.2 (PZT: 0.01 … 0.02); off if omitted"))
                     ->type_name("G");
  sub->add_option("--creep-t0", o->creep.t0_s, "creep time scale t0 in s, 1e-4 … 10")
      ->capture_default_str()
      ->needs(o->gamma_opt)
      ->type_name("S");
  sub->add_option("--creep-horizon", o->creep.horizon_s,
                  wrapped("creep memory in s: beyond it creep saturates; 10·t0 … 1e6"))
      ->capture_default_str()
      ->needs(o->gamma_opt)
      ->type_name("S");
  o->rate_opt = sub->add_option("--sample-rate-hz", o->creep.sample_rate_hz,
                                wrapped("rate of the targets for the creep model, 1 … 1e7 Hz "
                                        "[default: from --t-col]"))
                    ->needs(o->gamma_opt)
                    ->type_name("HZ");
  sub->add_option("--out,-o", o->out, "output file, '-' for stdout [default -]")->type_name("FILE");
  sub->callback([o, &args] {
    const GivenLoop g = args.one_loop("compensate");
    write_output(o->out, compensate(hce_of(g.spec), *o));
  });
}

}  // namespace spmscan::cli
