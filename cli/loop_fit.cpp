// loop_fit.cpp: `spmscan loop fit` — a loop identified from measured columns by least squares.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

#include "commands.hpp"
#include "fit/family_fit.hpp"
#include "fit/fit.hpp"
#include "model/loop.hpp"
#include "model/param_check.hpp"
#include "number_text.hpp"
#include "plot.hpp"
#include "table.hpp"

namespace spmscan::cli {
namespace {

using ojson = nlohmann::ordered_json;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct FitCliOptions {
  std::string file;
  int x_col = 0, y_col = 0, t_col = 0;
  double t_from = -kInf, t_to = kInf;
  double y_scale = 1.0;
  std::string model = "improved";
  std::string family;  // empty: the smooth loop by fit_loop
  int m = 0, n = 0;
  bool no_shift = false, no_skew = false;
  bool compact = false;
  std::string out = "-";
  std::string params_out;
  std::string plot;
  PlotStyle style;
  CLI::Option* t_from_opt = nullptr;
  CLI::Option* t_to_opt = nullptr;
};

// The points chosen from the table: the columns, and the rows inside the time window.
struct Data {
  Table table;
  int x_col = 0, y_col = 0;
  std::vector<std::size_t> rows;
  std::vector<double> x, y;
};

// x: --x-col, else the column headed "x", else the last column of numbers (other than --y-col);
// y: --y-col, else the column headed "y", else the nearest column of numbers left of x.
void choose_columns(Data& d, const FitCliOptions& o) {
  const Table& t = d.table;
  int x = o.x_col, y = o.y_col;
  if (x == 0) {
    x = t.named("x");
    if (x == 0 || x == y) x = t.last_numeric(t.width() + 1);
    if (x == y) x = t.last_numeric(y);
  }
  t.check_column(x, "--x-col");
  if (y == 0) {
    y = t.named("y");
    if (y == 0 || y == x) y = t.last_numeric(x);
    if (y == 0) {
      throw UsageError(t.source + " has no column of numbers left of x (column " +
                       std::to_string(x) + ") to take as y: give --y-col");
    }
  }
  t.check_column(y, "--y-col");
  if (x == y) {
    throw UsageError("invalid option --y-col = " + std::to_string(y) +
                     ": allowed a column other than x's (--x-col = " + std::to_string(x) + ")");
  }
  d.x_col = x;
  d.y_col = y;
}

// The rows with t_from ≤ t ≤ t_to in the time column, or every row.
void choose_rows(Data& d, const FitCliOptions& o) {
  const Table& t = d.table;
  if (o.t_col == 0) {
    for (std::size_t r = 0; r < t.rows(); ++r)
      d.rows.push_back(r);
    return;
  }
  t.check_column(o.t_col, "--t-col");
  if (!(o.t_from < o.t_to)) {
    throw UsageError("invalid option --t-to = " + check::num(o.t_to) +
                     ": allowed a time after --t-from = " + check::num(o.t_from));
  }
  const std::vector<double>& tc = t.columns[static_cast<std::size_t>(o.t_col - 1)];
  double lo = kInf, hi = -kInf;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (std::isnan(tc[r])) {
      throw UsageError(t.where(r) + ", column " + std::to_string(o.t_col) + ": empty cell");
    }
    lo = std::min(lo, tc[r]);
    hi = std::max(hi, tc[r]);
    if (tc[r] >= o.t_from && tc[r] <= o.t_to) d.rows.push_back(r);
  }
  if (d.rows.empty()) {
    throw UsageError("--t-from " + check::num(o.t_from) + " --t-to " + check::num(o.t_to) +
                     " selects no row of " + t.source + ": t (column " + std::to_string(o.t_col) +
                     ") spans " + check::num(lo) + " … " + check::num(hi));
  }
}

Data read_data(const FitCliOptions& o) {
  if (!std::isfinite(o.y_scale) || o.y_scale == 0.0) {
    throw UsageError("invalid option --y-scale = " + check::num(o.y_scale) +
                     ": allowed a finite number other than 0");
  }
  Data d;
  d.table = read_table(o.file);
  choose_columns(d, o);
  choose_rows(d, o);
  d.x = d.table.values(d.x_col, d.rows);
  d.y = d.table.values(d.y_col, d.rows);
  for (double& v : d.y)
    v *= o.y_scale;
  return d;
}

// fit_loop's errors name its options (m, n) or the data (x, y): say which flag or column.
std::string fit_error(const ParamError& e, const Data& d) {
  const std::string why = e.reason.empty() ? "" : " (" + e.reason + ")";
  if (e.field == "m" || e.field == "n") {
    return "invalid option --" + e.field + " = " + e.value + ": allowed " + e.allowed + why;
  }
  std::string field = e.field;
  if (field == "x") field += " (column " + std::to_string(d.x_col) + ")";
  if (field == "y") field += " (column " + std::to_string(d.y_col) + ")";
  if (field == "x, y") {
    field += " (columns " + std::to_string(d.x_col) + ", " + std::to_string(d.y_col) + ")";
  }
  return "cannot fit a loop to " + d.table.source + ": " + field + " = " + e.value + ": allowed " +
         e.allowed + why;
}

// A standard error; null where the data cannot determine the parameter (+inf).
ojson sigma(double v) {
  return std::isfinite(v) ? ojson(v) : ojson(nullptr);
}

ojson result_json(const FitResult& r, const Data& d, const FitCliOptions& o) {
  ojson j;
  j["params"] = to_json(r.params);
  const ApproximationErrors& e = r.errors;
  j["errors"] = {{"max_abs", e.max_abs},
                 {"max_rel_percent", e.max_rel_percent},
                 {"mean_rel_percent", e.mean_rel_percent},
                 {"rms", e.rms},
                 {"points", e.points},
                 {"ascending_points", e.ascending_points},
                 {"beyond_range_points", e.beyond_range_points}};
  const FitUncertainty& u = r.uncertainty;
  j["uncertainty"] = {{"a", sigma(u.a)},
                      {"bx", sigma(u.bx)},
                      {"by", sigma(u.by)},
                      {"dalpha1_rad", sigma(u.dalpha1_rad)},
                      {"dalpha2_rad", sigma(u.dalpha2_rad)},
                      {"skew_theta_rad", sigma(u.skew_theta_rad)},
                      {"x0", sigma(u.x0)},
                      {"y0", sigma(u.y0)}};
  j["m"] = r.m;
  j["n"] = r.n;
  ojson cands = ojson::array();
  for (const FitCandidate& c : r.candidates) {
    cands.push_back({{"m", c.m},
                     {"n", c.n},
                     {"rss", sigma(c.rss)},
                     {"bic", sigma(c.bic)},
                     {"mean_rel_percent", sigma(c.mean_rel_percent)},
                     {"refined", c.refined}});
  }
  j["candidates"] = std::move(cands);
  j["status"] = fit_status_name(r.status);
  j["converged"] = r.converged;
  j["iterations"] = r.iterations;
  j["evaluations"] = r.evaluations;
  j["x_reversals"] = r.x_reversals;
  j["y_reversals"] = r.y_reversals;
  j["model"] = o.model;
  j["free_parameters"] = r.free_parameters;
  j["residual_std"] = r.residual_std;
  j["bic"] = sigma(r.bic);
  ojson data = {{"source", d.table.source},
                {"x_col", d.x_col},
                {"y_col", d.y_col},
                {"y_scale", o.y_scale},
                {"rows", d.rows.size()},
                {"first_line", d.table.lines[d.rows.front()]},
                {"last_line", d.table.lines[d.rows.back()]}};
  if (o.t_col != 0) {
    data["t_col"] = o.t_col;
    if (o.t_from_opt->count() > 0) data["t_from"] = o.t_from;
    if (o.t_to_opt->count() > 0) data["t_to"] = o.t_to;
  }
  j["data"] = std::move(data);
  return j;
}

ojson family_result_json(const FamilyFitResult& r, const Data& d, const FitCliOptions& o) {
  ojson j;
  j["params"] = to_json(r.spec);
  ojson se;
  for (std::size_t i = 0; i < r.keys.size() && i < r.standard_errors.size(); ++i)
    se[r.keys[i]] = sigma(r.standard_errors[i]);
  j["uncertainty"] = std::move(se);
  const ApproximationErrors& e = r.errors;
  j["errors"] = {{"max_abs", e.max_abs},
                 {"max_rel_percent", e.max_rel_percent},
                 {"mean_rel_percent", e.mean_rel_percent},
                 {"rms", e.rms},
                 {"points", e.points}};
  j["residual_std"] = r.residual_std;
  j["iterations"] = r.iterations;
  j["converged"] = r.converged;
  j["family"] = o.family;
  j["data"] = {{"source", d.table.source},
               {"x_col", d.x_col},
               {"y_col", d.y_col},
               {"y_scale", o.y_scale},
               {"rows", d.rows.size()}};
  return j;
}

// An axis label: the column's header name if it has one, else its number.
std::string column_label(const Data& d, const char* axis, int col, double scale) {
  const Table& t = d.table;
  std::string s = static_cast<int>(t.header.size()) == t.width() &&
                          !t.header[static_cast<std::size_t>(col - 1)].empty()
                      ? t.header[static_cast<std::size_t>(col - 1)]
                      : std::string(axis) + " (column " + std::to_string(col) + ")";
  if (scale != 1.0) s += " × " + display_num(scale);
  return s;
}

// The format of --plot, from its extension.
std::string plot_format(const std::string& plot) {
  const auto dot = plot.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : plot.substr(dot + 1);
  if (ext != "svg" && ext != "png" && ext != "pdf") {
    throw UsageError("invalid option --plot = " + plot +
                     ": allowed a file ending in .svg, .png or .pdf");
  }
  return ext;
}

void write_plot(const FitResult& r, const Data& d, const FitCliOptions& o) {
  PlotStyle s = o.style;
  s.format = plot_format(o.plot);
  const Loop loop = Loop::make(r.params).value();  // fit_loop returns validated parameters
  PlotCurve pc = plain_curve(loop);
  const ApproximationErrors& e = r.errors;
  pc.legend.push_back("fit: ⟨δ⟩ = " + display_num(e.mean_rel_percent, 3) + " %, δ = " +
                      display_num(e.max_rel_percent, 3) + " %, σ = " + display_num(e.rms, 3));
  const std::string name = std::filesystem::path(d.table.source).filename().string();
  if (s.title.empty()) {
    std::string type = loop_type_name(loop_type(r.n));
    type[0] = static_cast<char>(type[0] - 'a' + 'A');
    s.title = type + " loop fitted to " + name;
  }
  if (s.subtitle.empty()) {
    std::string window;
    if (o.t_col != 0) {
      const auto& tc = d.table.columns[static_cast<std::size_t>(o.t_col - 1)];
      window = ", t " + display_num(tc[d.rows.front()]) + " … " + display_num(tc[d.rows.back()]);
    }
    s.subtitle = name + window + ": " + std::to_string(d.rows.size()) + " points; " +
                 (o.model == "1995" ? "1995 model (1995:1, 5)" : "improved model (2020:13, 29)") +
                 ", ⟨δ⟩ = " + display_num(e.mean_rel_percent, 3) + " % (2020:90)";
  }
  if (s.x_label.empty()) s.x_label = column_label(d, "x", d.x_col, 1.0);
  if (s.y_label.empty()) s.y_label = column_label(d, "y", d.y_col, o.y_scale);
  PlotPoints points{d.x, d.y, "measured, " + std::to_string(d.rows.size()) + " points"};
  write_output(o.plot, render_plot({pc}, s, {points}));
}

// The subcommand's help footer: the input format, the output keys, examples.
void set_fit_footer(CLI::App* sub) {
  sub->footer(
      "Input: columns of numbers, comma-, semicolon- or whitespace-separated (the separator of\n"
      "the first line read); empty cells are allowed where no column used needs them (e.g. an\n"
      "empty first column). Blank lines, lines starting with # and header lines before the\n"
      "first row of numbers (holding no number) are skipped. Columns: x is the drive (e.g.\n"
      "voltage), y the response (displacement); default x = the column headed \"x\", else the\n"
      "last column of numbers; y = the column headed \"y\", else the nearest column of numbers\n"
      "left of x. So `spmscan loop sample` output (alpha_rad,x,y) and files of time,\n"
      "displacement, voltage both need no --x-col/--y-col. Rows are taken in file order.\n"
      "\n"
      "Output keys: params (the loop parameter object, ready for --params), errors {max_abs,\n"
      "max_rel_percent, mean_rel_percent (⟨δ⟩, 2020:90), rms, points, ascending_points,\n"
      "beyond_range_points}, uncertainty (1σ per fitted parameter; 0 held fixed, null\n"
      "undetermined), m, n, candidates [{m, n, rss, bic, mean_rel_percent, refined}], status,\n"
      "converged, iterations, evaluations, x_reversals, y_reversals, model, free_parameters,\n"
      "residual_std, bic, data {source, x_col, y_col, y_scale, rows, first_line, last_line,\n"
      "t_col, t_from, t_to}. Powers chosen automatically: m from 1, 3, 5, 7 and n from 1, 3, 5\n"
      "by the lowest BIC, ties to the smallest m + n; give --n 2 (or 4 …) for a Crescent.\n"
      "\n"
      "Examples:\n"
      "  spmscan loop fit data.csv --t-col 2 --t-from 3.356 --t-to 4.356 --y-scale 1000\n"
      "  spmscan loop sample --n 1 | spmscan loop fit - --model 1995 -o leaf-fit.json\n"
      "  spmscan loop fit data.csv --plot fit.png --params-out loop.json -o fit.json\n"
      "  spmscan loop compensate --params loop.json trajectory.txt > drive.csv");
}

// The data: file, columns, time window, y scale.
void add_data_options(CLI::App* sub, FitCliOptions& opts) {
  FitCliOptions* o = &opts;
  sub->add_option("file", o->file,
                  "measured points: a text file of columns (see below), - for stdin")
      ->required()
      ->type_name("FILE");
  sub->add_option("--x-col", o->x_col,
                  wrapped("column (from 1) of the drive x [default: headed \"x\", else the last "
                          "column of numbers]"))
      ->check(CLI::Range(1, 100000))
      ->type_name("N");
  sub->add_option("--y-col", o->y_col,
                  wrapped("column of the response y [default: headed \"y\", else the nearest "
                          "column of numbers left of x]"))
      ->check(CLI::Range(1, 100000))
      ->type_name("N");
  sub->add_option("--t-col", o->t_col, "column of the time, for --t-from and --t-to")
      ->check(CLI::Range(1, 100000))
      ->type_name("N");
  o->t_from_opt = sub->add_option("--t-from", o->t_from, "fit only the rows with t ≥ this time")
                      ->type_name("T")
                      ->needs("--t-col");
  o->t_to_opt = sub->add_option("--t-to", o->t_to, "fit only the rows with t ≤ this time")
                    ->type_name("T")
                    ->needs("--t-col");
  sub->add_option("--y-scale", o->y_scale,
                  wrapped("multiply y by this before fitting, e.g. 1000 for µm to nm; −1 turns "
                          "a clockwise loop round [default 1]"))
      ->type_name("K");
}

// The model: smooth loop (model, powers, shift, skew) or a family.
void add_model_options(CLI::App* sub, FitCliOptions& opts) {
  FitCliOptions* o = &opts;
  sub->add_option("--model", o->model,
                  wrapped("1995: a, bx, by, m, n and the shift x0, y0 (1995:1, 5); improved: "
                          "also the phase shifts Δα1, Δα2 and the skew θ (2020:13, 29)"))
      ->check(CLI::IsMember({"1995", "improved"}))
      ->capture_default_str()
      ->type_name("MODEL");
  sub->add_option("--m", o->m,
                  wrapped("curvature power m, odd 1 … 99; 0 or omitted: chosen from 1, 3, 5, 7"))
      ->check(CLI::Range(0, kMaxPower))
      ->type_name("ODD");
  sub->add_option("--n", o->n,
                  wrapped("type power n (1 Leaf, even Crescent, odd ≥ 3 Classical), 1 … 99; 0 "
                          "or omitted: chosen from 1, 3, 5"))
      ->check(CLI::Range(0, kMaxPower))
      ->type_name("INT");
  sub->add_option("--family", o->family,
                  wrapped("fit a loop of this family instead (fit_family: backlash_gain or a "
                          "named Fig. 20 loop, 2020:47–56); --model, --m, --n do not apply"))
      ->type_name("NAME");
  sub->add_flag("--no-shift", o->no_shift, "keep x0 = y0 = 0 instead of fitting the shift");
  sub->add_flag("--no-skew", o->no_skew, "improved model: keep the skew θ at 0");
}

// The outputs: the JSON, the params file and the plot with its style.
void add_output_options(CLI::App* sub, FitCliOptions& opts) {
  FitCliOptions* o = &opts;
  PlotStyle& s = o->style;
  sub->add_option("--out,-o", o->out, "output file for the JSON, '-' for stdout [default -]")
      ->type_name("FILE");
  sub->add_flag("--compact", o->compact, "print the JSON on one line instead of indented");
  sub->add_option("--params-out", o->params_out,
                  wrapped("also write the fitted loop parameter object alone (the \"params\" "
                          "of the output) to this file, for --params of the other commands"))
      ->type_name("FILE");
  sub->add_option("--plot", o->plot,
                  wrapped("also draw the measured points and the fitted loop to this .svg, .png "
                          "or .pdf file"))
      ->type_name("FILE");
  sub->add_option("--title", s.title,
                  wrapped("--plot heading [default \"<Type> loop fitted to <file>\"]"))
      ->type_name("TEXT");
  sub->add_option("--x-label", s.x_label,
                  wrapped("--plot x axis label [default: the column's header, else \"x (column "
                          "N)\"]"))
      ->type_name("TEXT");
  sub->add_option("--y-label", s.y_label, "--plot y axis label [default likewise]")
      ->type_name("TEXT");
  sub->add_option("--width", s.width, "--plot width in points (PNG pixels at --scale 1)")
      ->check(CLI::Range(400, 8000))
      ->capture_default_str();
  sub->add_option("--height", s.height, "--plot height in points")
      ->check(CLI::Range(300, 8000))
      ->capture_default_str();
  sub->add_option("--scale", s.png_scale, "--plot PNG pixels per point")
      ->check(CLI::Range(0.25, 8.0))
      ->capture_default_str();
}

// `spmscan loop`'s parameter options do not apply to fit, which finds the parameters.
void refuse_loop_params(const CLI::App* parent, const LoopArgs& args) {
  std::string given = args.given_flags();
  if (parent->get_option("--params")->count() > 0) {
    given = "--params" + (given.empty() ? "" : ", " + given);
  }
  if (!given.empty()) {
    throw UsageError("loop parameter options (" + given +
                     ") do not apply to spmscan loop fit, which finds the parameters; give "
                     "fit's own --m and --n after `fit`");
  }
}

// fit_family on the data: the JSON, the spec and the plot.
void run_family_fit(const FitCliOptions* o, const Data& d) {
  FamilyFitOptions fo;
  fo.family = o->family;
  const Result<FamilyFitResult> r = fit_family(d.x, d.y, fo);
  if (!r) {
    const ParamError& e = r.error();
    throw UsageError(e.field == "family"
                         ? "invalid option --family = " + e.value + ": allowed " + e.allowed
                         : fit_error(e, d));
  }
  write_output(o->out, family_result_json(r.value(), d, *o).dump(o->compact ? -1 : 2) + "\n");
  if (!o->params_out.empty()) write_output(o->params_out, to_json(r->spec).dump(2) + "\n");
  if (!o->plot.empty()) {
    PlotStyle s = o->style;
    s.format = plot_format(o->plot);
    const auto c = make_family(r->spec).value();  // fit_family returns a valid spec
    if (s.title.empty()) s.title = o->family + " loop fitted to " + d.table.source;
    if (s.x_label.empty()) s.x_label = column_label(d, "x", d.x_col, 1.0);
    if (s.y_label.empty()) s.y_label = column_label(d, "y", d.y_col, o->y_scale);
    PlotPoints points{d.x, d.y, "measured, " + std::to_string(d.rows.size()) + " points"};
    write_output(o->plot, render_plot({family_curve(*c)}, s, {points}));
  }
}

// fit_loop on the data: the JSON, the params and the plot.
void run_loop_fit(const FitCliOptions* o, const Data& d) {
  FitOptions fo;
  fo.model = o->model == "1995" ? FitModel::k1995 : FitModel::kImproved;
  fo.m = o->m;
  fo.n = o->n;
  fo.fit_shift = !o->no_shift;
  fo.fit_skew = !o->no_skew;
  const Result<FitResult> r = fit_loop(d.x, d.y, fo);
  if (!r) throw UsageError(fit_error(r.error(), d));
  write_output(o->out, result_json(r.value(), d, *o).dump(o->compact ? -1 : 2) + "\n");
  if (!o->params_out.empty()) write_output(o->params_out, to_json(r->params).dump(2) + "\n");
  if (!o->plot.empty()) write_plot(r.value(), d, *o);
}

}  // namespace

void add_loop_fit(CLI::App& loop, const LoopArgs& args) {
  auto o = std::make_shared<FitCliOptions>();
  // No fallthrough: fit finds the loop parameters, it takes none of `spmscan loop`'s.
  CLI::App* sub = loop.add_subcommand(
      "fit", "identify a loop from measured points (least squares), as one JSON object");
  set_fit_footer(sub);
  add_data_options(sub, *o);
  add_model_options(sub, *o);
  add_output_options(sub, *o);
  CLI::App* parent = &loop;
  sub->callback([o, &args, parent] {
    refuse_loop_params(parent, args);
    if (!o->plot.empty()) plot_format(o->plot);  // before the work, not after the JSON is out
    const Data d = read_data(*o);
    if (!o->family.empty()) {
      run_family_fit(o.get(), d);
    } else {
      run_loop_fit(o.get(), d);
    }
  });
}

}  // namespace spmscan::cli
