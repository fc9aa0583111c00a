// test_cli_fit.cpp: `spmscan loop fit` and `spmscan loop compensate` run as a user would.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "../real_data.hpp"
#include "cli_fixture.hpp"
#include "model/loop.hpp"
#include "schema/loop_json.hpp"

namespace spmscan {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kPi = std::numbers::pi;

using testing_cli::Outcome;

// The runner, with helpers of its own.
class CliFit : public testing_cli::CliFixture {
 protected:
  // Runs a command that must succeed and print one JSON value.
  json run_json(const std::vector<std::string>& args, const std::string& input = "") const {
    const Outcome r = run(args, input);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json::object();
  }

  // `spmscan loop sample` of a loop, written to a CSV file (header alpha_rad,x,y).
  fs::path sample(const std::string& name, const std::vector<std::string>& loop_flags,
                  int count = 400) const {
    std::vector<std::string> args = {"loop",  "sample",           "--count", std::to_string(count),
                                     "--out", file(name).string()};
    args.insert(args.end(), loop_flags.begin(), loop_flags.end());
    const Outcome r = run(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return file(name);
  }
};

// The measured loop of /work/shared/data (see its README), found from this file's place.
fs::path real_data() {
  return testing_data::real_loop_path();
}

LoopParams params_of(const json& j) {
  auto p = loop_params_from_json(j);
  EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message());
  return p.ok() ? p.value() : LoopParams{};
}

// Rows of a CSV whose last column is text (compensate's status): numbers, then that text.
struct CsvRow {
  std::vector<double> v;
  std::string status;
};
std::vector<CsvRow> parse_rows(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::getline(in, *header);
  std::vector<CsvRow> rows;
  for (std::string line; std::getline(in, line);) {
    CsvRow row;
    std::istringstream cells(line);
    std::vector<std::string> c;
    for (std::string s; std::getline(cells, s, ',');)
      c.push_back(s);
    row.status = c.back();
    for (std::size_t i = 0; i + 1 < c.size(); ++i)
      row.v.push_back(std::stod(c[i]));
    rows.push_back(row);
  }
  return rows;
}

// The forward model: the y of branch b of the loop at drive x, by bisection on α over the branch.
// Valid where x is monotone along the branch (monotone_branch): a Leaf loop, not a Classical one,
// whose x has an extremum at each split point (dx/dα = 0 there for n ≥ 2).
double forward_y(const Loop& loop, Branch b, double x) {
  double lo = loop.branch_start(b), hi = lo + kPi;
  const double sign = loop.at(hi).x > loop.at(lo).x ? 1.0 : -1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (sign * (loop.at(mid).x - x) < 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return loop.at(0.5 * (lo + hi)).y;
}

bool monotone_branch(const Loop& loop, Branch b) {
  const double a0 = loop.branch_start(b);
  const double sign = b == Branch::kAscending ? 1.0 : -1.0;
  for (int i = 1; i <= 4000; ++i) {
    if (sign * (loop.at(a0 + kPi * i / 4000).x - loop.at(a0 + kPi * (i - 1) / 4000).x) <= 0.0)
      return false;
  }
  return true;
}

// The model's x on branch b where y is the target: α from y = by·sin(α + Δα3) + y0 by asin (the
// HCE itself uses no trigonometric call), then x(α) from the Loop.
double branch_x(const Loop& loop, Branch b, double y) {
  const LoopParams& p = loop.params();
  const double psi = std::asin(std::clamp((y - p.y0) / p.by, -1.0, 1.0));
  return loop.at((b == Branch::kAscending ? psi : kPi - psi) - p.dalpha3_rad).x;
}

// --- fit -------------------------------------------------------------------------------------

// A 1995 loop with a shift, drawn by `spmscan loop sample`, comes back from `spmscan loop fit`
// with its powers found automatically and its parameters to 1e-6; the params object it prints
// is accepted by --params as it stands, and -o writes the same JSON.
TEST_F(CliFit, FitRecoversA1995LoopSampledByTheCli) {
  const fs::path data = sample("s53.csv", {"--a", "0.25", "--bx", "0.6", "--by", "0.8", "--m", "5",
                                           "--n", "3", "--x0", "0.05", "--y0", "-0.03"});
  const json j = run_json({"loop", "fit", data.string(), "--model", "1995"});
  ASSERT_TRUE(j.contains("params")) << j.dump();
  EXPECT_EQ(j["m"], 5);
  EXPECT_EQ(j["n"], 3);
  const LoopParams p = params_of(j["params"]);
  EXPECT_NEAR(p.a, 0.25, 1e-6);
  EXPECT_NEAR(p.bx, 0.6, 1e-6);
  EXPECT_NEAR(p.by, 0.8, 1e-6);
  EXPECT_NEAR(p.x0, 0.05, 1e-6);
  EXPECT_NEAR(p.y0, -0.03, 1e-6);
  EXPECT_EQ(p.dalpha1_rad, 0.0);  // the 1995 model has no phase shifts …
  EXPECT_EQ(p.skew_theta_rad, 0.0);
  EXPECT_EQ(j["uncertainty"]["dalpha1_rad"], 0.0);  // … they are held, not fitted
  EXPECT_EQ(j["model"], "1995");
  EXPECT_LT(j["errors"]["mean_rel_percent"].get<double>(), 1e-4);
  EXPECT_EQ(j["errors"]["points"], 400);
  EXPECT_EQ(j["status"], "converged");
  EXPECT_EQ(j["candidates"].size(), 12u);  // m ∈ {1, 3, 5, 7} × n ∈ {1, 3, 5}
  for (const auto& c : j["candidates"])
    EXPECT_TRUE(c.contains("m") && c.contains("n") && c.contains("bic")) << c.dump();
  EXPECT_GE(j["x_reversals"].get<int>(), 1);
  EXPECT_GE(j["y_reversals"].get<int>(), 1);
  EXPECT_EQ(j["data"]["x_col"], 2);  // the columns headed x and y
  EXPECT_EQ(j["data"]["y_col"], 3);

  // The params object feeds back into --params unchanged.
  const json props = run_json({"loop", "props", "--params", "-"}, j["params"].dump());
  EXPECT_EQ(params_of(props["params"]), p);

  const fs::path out = file("fit.json"), po = file("loop.json");
  const Outcome r = run({"loop", "fit", data.string(), "--model", "1995", "-o", out.string(),
                         "--params-out", po.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(json::parse(read(out)), j);
  EXPECT_EQ(json::parse(read(po)), j["params"]);  // --params-out: the object alone
  const json props2 = run_json({"loop", "props", "--params", po.string()});
  EXPECT_EQ(params_of(props2["params"]), p);
}

// The improved model recovers phase shifts and the skew (2020:13, 29) of a loop with m = 3,
// n = 5 (where they do not trade off); --no-skew holds θ at 0, --model 1995 all three.
TEST_F(CliFit, FitRecoversPhaseShiftsAndSkewWithTheImprovedModel) {
  const fs::path data = sample("s35.csv", {"--a", "0.1", "--m", "3", "--n", "5", "--skew-theta-rad",
                                           "0.2", "--dalpha1-rad", "0.05", "--x0", "0.02"});
  const json j = run_json({"loop", "fit", data.string(), "--m", "3", "--n", "5"});
  const LoopParams p = params_of(j["params"]);
  EXPECT_NEAR(p.a, 0.1, 1e-5);
  EXPECT_NEAR(p.bx, 0.6, 1e-5);
  EXPECT_NEAR(p.by, 0.8, 1e-5);
  EXPECT_NEAR(p.dalpha1_rad, 0.05, 1e-4);
  EXPECT_NEAR(p.dalpha2_rad, 0.0, 1e-4);
  EXPECT_NEAR(p.skew_theta_rad, 0.2, 1e-4);
  EXPECT_NEAR(p.x0, 0.02, 1e-5);
  EXPECT_EQ(j["model"], "improved");
  EXPECT_EQ(j["free_parameters"], 8);
  const double full = j["errors"]["mean_rel_percent"].get<double>();
  EXPECT_LT(full, 1e-3);

  const json ns = run_json({"loop", "fit", data.string(), "--m", "3", "--n", "5", "--no-skew"});
  EXPECT_EQ(ns["params"]["skew_theta_rad"], 0.0);
  EXPECT_EQ(ns["uncertainty"]["skew_theta_rad"], 0.0);
  EXPECT_EQ(ns["free_parameters"], 7);
  EXPECT_GT(ns["errors"]["mean_rel_percent"].get<double>(), 100 * full);

  const json old =
      run_json({"loop", "fit", data.string(), "--m", "3", "--n", "5", "--model", "1995"});
  EXPECT_EQ(old["params"]["dalpha1_rad"], 0.0);
  EXPECT_EQ(old["params"]["dalpha2_rad"], 0.0);
  EXPECT_EQ(old["params"]["skew_theta_rad"], 0.0);
}

// --no-shift keeps x0 = y0 = 0 (FitOptions::fit_shift: "false keeps them at 0"), so a shifted
// loop is fitted worse than with the shift free.
TEST_F(CliFit, FitNoShiftKeepsTheShiftAtZero) {
  const fs::path data =
      sample("s53.csv", {"--a", "0.25", "--m", "5", "--n", "3", "--x0", "0.05", "--y0", "-0.03"});
  const json j = run_json({"loop", "fit", data.string(), "--model", "1995", "--no-shift"});
  EXPECT_EQ(j["params"]["x0"], 0.0);
  EXPECT_EQ(j["params"]["y0"], 0.0);
  EXPECT_EQ(j["uncertainty"]["x0"], 0.0);
  EXPECT_EQ(j["free_parameters"], 3);
}

// Whitespace-separated columns with # comments and a header, and comma-separated ones with an
// empty first column, read as the same points.
TEST_F(CliFit, FitReadsWhitespaceAndCsvWithAnEmptyFirstColumn) {
  const fs::path csv = sample("s.csv", {"--a", "0.25", "--n", "1"}, 200);
  std::istringstream in(read(csv));
  std::string ws = "# a leaf loop\n  angle   drive   response\n", lead = ",alpha,x,y\n", line;
  std::getline(in, line);  // the header alpha_rad,x,y
  for (int i = 0; std::getline(in, line); ++i) {
    std::string cells = line;
    std::replace(cells.begin(), cells.end(), ',', '\t');
    ws += (i % 50 == 0 ? "# every 50 rows a comment\n\n" : "") + cells + "   \n";
    lead += "," + line + "\r\n";
  }
  const json a = run_json({"loop", "fit", csv.string(), "--model", "1995"});
  const json b = run_json({"loop", "fit", write("s.txt", ws).string(), "--model", "1995", "--x-col",
                           "2", "--y-col", "3"});
  const json c = run_json({"loop", "fit", write("lead.csv", lead).string(), "--model", "1995"});
  EXPECT_EQ(a["params"], b["params"]);
  EXPECT_EQ(a["params"], c["params"]);
  EXPECT_EQ(c["data"]["x_col"], 3);
  EXPECT_EQ(b["errors"]["points"], 200);
  EXPECT_NEAR(a["params"]["a"].get<double>(), 0.25, 1e-6);
  // Read from stdin as well.
  const json d = run_json({"loop", "fit", "-", "--model", "1995"}, read(csv));
  EXPECT_EQ(a["params"], d["params"]);
  EXPECT_EQ(d["data"]["source"], "stdin");
}

// The measured piezo loop: one cycle (t = 3.356 … 4.356 s, 5000 samples at 5 kHz), µm → nm.
// Measured ⟨δ⟩ (2020:90): 0.160 % improved model (m = 1, n = 5), 0.464 % 1995 model (m = n = 1);
// asserted below 0.20 % and 0.55 %, and the improved model better, as the 2020 paper reports.
TEST_F(CliFit, FitRealPiezoLoopInAOneSecondWindow) {
  SPMSCAN_REQUIRE_REAL_DATA();
  const fs::path data = real_data();
  const std::vector<std::string> window = {"loop",  "fit",       data.string(), "--t-col",
                                           "2",     "--t-from",  "3.356",       "--t-to",
                                           "4.356", "--y-scale", "1000"};
  const json j = run_json(window);
  ASSERT_TRUE(j.contains("errors")) << j.dump();
  const double improved = j["errors"]["mean_rel_percent"].get<double>();
  std::printf("real loop, improved model: <delta> = %.4f %%, m = %d, n = %d\n", improved,
              j["m"].get<int>(), j["n"].get<int>());
  EXPECT_LT(improved, 0.20);
  EXPECT_EQ(j["data"]["x_col"], 4);                           // voltage: the last column
  EXPECT_EQ(j["data"]["y_col"], 3);                           // displacement: the one before
  EXPECT_NEAR(j["errors"]["points"].get<double>(), 5000, 2);  // 1 s at 5 kHz
  EXPECT_EQ(j["converged"], true);
  const LoopParams p = params_of(j["params"]);
  EXPECT_NEAR(p.by, 19600, 400);  // ±19.7 µm (README), in nm
  EXPECT_NEAR(p.bx, 150, 5);      // 150 V amplitude
  EXPECT_GT(p.a, 0.0);

  std::vector<std::string> old = window;
  old.insert(old.end(), {"--model", "1995"});
  const json k = run_json(old);
  const double classic = k["errors"]["mean_rel_percent"].get<double>();
  std::printf("real loop, 1995 model: <delta> = %.4f %%\n", classic);
  EXPECT_LT(classic, 0.55);
  EXPECT_LT(improved, classic);
}

// --plot draws the points and the fitted loop: a PNG of the asked size, and in SVG one dot per
// measured point (one path of discs: a move-to per point) besides the JSON on stdout.
TEST_F(CliFit, FitPlotWritesPngAndDrawsEveryPoint) {
  SPMSCAN_REQUIRE_REAL_DATA();
  const fs::path data = real_data();
  const fs::path png = file("fit.png");
  const Outcome r =
      run({"loop", "fit", data.string(), "--t-col", "2", "--t-from", "3.356", "--t-to", "4.356",
           "--plot", png.string(), "--width", "900", "--height", "600", "--scale", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(json::parse(r.out).contains("params"));
  expect_png(read(png), 1800u, 1200u);

  const fs::path csv = sample("s.csv", {"--n", "1"}, 321);
  const fs::path svg = file("fit.svg");
  ASSERT_EQ(run({"loop", "fit", csv.string(), "--plot", svg.string()}).exit_code, 0);
  const std::string s = read(svg);
  const std::size_t at = s.find("fill-opacity:0.5;");  // the dots' path
  ASSERT_NE(at, std::string::npos);
  const std::size_t d0 = s.find(" d=\"", at), d1 = s.find('"', d0 + 4);
  const std::string d = s.substr(d0, d1 - d0);
  EXPECT_EQ(std::count(d.begin(), d.end(), 'M'), 321);
}

// Bad data: exit 2, one line naming the file's line and column, or the field and its column.
TEST_F(CliFit, FitBadDataIsExit2NamingLineAndColumn) {
  const std::string good = "1,2,3\n2,3,1\n";
  expect_usage_error(run({"loop", "fit", write("a.csv", "# c\nt,x,y\n" + good + "3,abc,4\n")}),
                     {"a.csv line 5, column 2", "\"abc\"", "not a number"});
  expect_usage_error(run({"loop", "fit", write("b.csv", good + "3,4\n")}),
                     {"b.csv line 3", "2 columns", "line 1) has 3"});
  expect_usage_error(run({"loop", "fit", write("c.csv", good + "3,,4\n"), "--y-col", "2"}),
                     {"c.csv line 3, column 2", "empty cell"});
  expect_usage_error(run({"loop", "fit", write("d.csv", "chan,1,2\n" + good)}),
                     {"d.csv line 1, column 1", "\"chan\""});
  expect_usage_error(run({"loop", "fit", write("e.txt", "1 2\n2 nan\n")}),
                     {"e.txt line 2, column 2", "not a finite number"});
  expect_usage_error(run({"loop", "fit", "-"}, "1 2\n2 x3\n"), {"stdin line 2, column 2"});
  expect_usage_error(run({"loop", "fit", write("f.txt", "# only a comment\n")}),
                     {"f.txt", "no rows of numbers"});
  expect_usage_error(run({"loop", "fit", file("none.csv").string()}), {"cannot read", "none.csv"});
  // fit_loop's errors name the field; the CLI adds the column.
  expect_usage_error(run({"loop", "fit", write("g.csv", good)}),
                     {"cannot fit", "x (column 3)", "at least 20 points"});
  const fs::path s = sample("s.csv", {});
  expect_usage_error(run({"loop", "fit", s, "--m", "2"}), {"--m = 2", "odd integer"});
  expect_usage_error(run({"loop", "fit", s, "--x-col", "7"}), {"--x-col = 7", "1 … 3"});
  expect_usage_error(run({"loop", "fit", s, "--t-col", "1", "--t-from", "9", "--t-to", "10"}),
                     {"selects no row", "column 1"});
  expect_usage_error(run({"loop", "fit", s, "--t-from", "0"}), {"--t-from", "--t-col"});
  expect_usage_error(run({"loop", "fit", s, "--y-scale", "-1"}), {"clockwise"});
  expect_usage_error(run({"loop", "fit", s, "--plot", file("p.txt").string()}),
                     {"--plot", ".svg, .png or .pdf"});
  // Loop parameters do not apply: fit finds them.
  expect_usage_error(run({"loop", "--a", "0.3", "fit", s}), {"--a", "do not apply"});
}

// --- compensate ------------------------------------------------------------------------------

// The drives that compensate writes lie on the model's loop (Loop) at their targets, on both
// branches of the limit cycle; for the Leaf loop, whose branches are monotone in x, the forward
// model x → y gives the targets back. After a minor loop (a turn at 0.3·by, back to −0.2·by) the
// memory wipes it out and the major ascending branch is followed again; inside the minor loop
// the drives are on neither major branch, and for the Leaf they lie between them. (For the
// Classical loop the scaled minor branch (1995 Fig. 2) leaves the limit cycle: not asserted.)
TEST_F(CliFit, CompensateDrivesReproduceTheTargetsThroughTheForwardModel) {
  struct Case {
    const char* name;
    LoopParams p;
  };
  LoopParams leaf;  // 1995 Table II
  leaf.a = 32.6, leaf.bx = 300, leaf.by = 955, leaf.m = 3, leaf.n = 1;
  LoopParams shifted;  // the default Classical loop, shifted
  shifted.x0 = 0.1, shifted.y0 = -0.05;
  for (const Case& c : {Case{"leaf", leaf}, Case{"classical", shifted}}) {
    SCOPED_TRACE(c.name);
    const Loop loop = Loop::make(c.p).value();
    const bool monotone =
        monotone_branch(loop, Branch::kAscending) && monotone_branch(loop, Branch::kDescending);
    EXPECT_EQ(monotone, c.p.n == 1);
    const double by = c.p.by;
    // Legs of the trajectory: to 0.3 (rising), to −0.2, to +1, to −1 (in units of by about y0).
    std::vector<double> y;
    std::vector<int> leg;
    double at = -1.0;
    const double ends[] = {0.3, -0.2, 1.0, -1.0};
    for (int k = 0; k < 4; ++k) {
      const int steps = 100;
      const double from = at;
      for (int i = k == 0 ? 0 : 1; i <= steps; ++i) {
        y.push_back(c.p.y0 + by * (from + (ends[k] - from) * i / steps));
        leg.push_back(k);
      }
      at = ends[k];
    }
    std::string traj = "# desired displacement\n";
    for (double v : y) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g\n", v);
      traj += buf;
    }
    const fs::path pf = write("p.json", to_json(c.p).dump());
    const Outcome r =
        run({"loop", "compensate", "--params", pf.string(), write("traj.txt", traj).string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::string header;
    const auto rows = parse_rows(r.out, &header);
    EXPECT_EQ(header, "y_target,x_drive,status");
    ASSERT_EQ(rows.size(), y.size());
    double worst_x = 0.0, worst_y = 0.0;
    int on_major = 0, inside = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      ASSERT_EQ(rows[i].v.size(), 2u);
      EXPECT_EQ(rows[i].v[0], y[i]);
      EXPECT_EQ(rows[i].status, "ok") << i;
      const double x = rows[i].v[1], s = (y[i] - c.p.y0) / by;
      // Major branches: the first rise, the rise beyond the minor loop's top, the last fall.
      const bool major_up = leg[i] == 0 || (leg[i] == 2 && s > 0.3 + 1e-9);
      const double x_up = branch_x(loop, Branch::kAscending, y[i]);
      const double x_down = branch_x(loop, Branch::kDescending, y[i]);
      if (major_up || leg[i] == 3) {
        worst_x = std::max(worst_x, std::abs(x - (major_up ? x_up : x_down)) / c.p.bx);
        if (monotone) {
          const double yf = forward_y(loop, major_up ? Branch::kAscending : Branch::kDescending, x);
          worst_y = std::max(worst_y, std::abs(yf - y[i]) / by);
        }
        ++on_major;
      } else if (s > -0.2 + 0.02 && s < 0.3 - 0.02) {
        EXPECT_GT(std::min(std::abs(x - x_up), std::abs(x - x_down)), 1e-3 * c.p.bx) << i;
        if (monotone) {
          EXPECT_GT(x, x_down) << i;
          EXPECT_LT(x, x_up) << i;
        }
        ++inside;
      }
    }
    EXPECT_GT(on_major, 240);
    EXPECT_GT(inside, 50);
    EXPECT_LT(worst_x, 1e-12);
    EXPECT_LT(worst_y, 1e-9);
    std::printf("%s: worst |x_drive − x_model|/bx = %.2e", c.name, worst_x);
    if (monotone) std::printf(", |y_forward − y_target|/by = %.2e", worst_y);
    std::printf("\n");
  }
}

// --start upper: the memory begins at the upper saturation point, so targets falling from 0.2·by
// follow the major descending branch; from the default lower start the first target is reached
// by rising (ascending branch) and the fall after it is a minor branch, off the major one. Targets
// beyond ±by are clamped to the saturation drives.
TEST_F(CliFit, CompensateStartUpperAndClamping) {
  const Loop loop = Loop::make(LoopParams{}).value();
  std::string traj;
  for (int i = 0; i <= 40; ++i)
    traj += std::to_string(0.16 - 0.8 * i / 40) + "\n";
  const Outcome r = run({"loop", "compensate", "--start", "upper", "-"}, traj);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  const auto rows = parse_rows(r.out, &header);
  ASSERT_EQ(rows.size(), 41u);
  for (const auto& row : rows)
    EXPECT_NEAR(row.v[1], branch_x(loop, Branch::kDescending, row.v[0]), 1e-12);
  const Outcome lower = run({"loop", "compensate", "--start", "lower", "-"}, traj);
  ASSERT_EQ(lower.exit_code, 0) << lower.err;
  const auto lr = parse_rows(lower.out, &header);
  ASSERT_EQ(lr.size(), 41u);
  EXPECT_NEAR(lr[0].v[1], branch_x(loop, Branch::kAscending, 0.16), 1e-12);
  EXPECT_GT(std::abs(lr[20].v[1] - branch_x(loop, Branch::kDescending, lr[20].v[0])), 0.01);

  const Outcome c = run({"loop", "compensate", "-"}, "0\n0.9\n-0.9\n");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto cr = parse_rows(c.out, &header);
  ASSERT_EQ(cr.size(), 3u);
  EXPECT_EQ(cr[0].status, "ok");
  EXPECT_EQ(cr[1].status, "clamped_high");
  EXPECT_NEAR(cr[1].v[1], 0.6, 1e-12);  // bx: the upper saturation point
  EXPECT_EQ(cr[2].status, "clamped_low");
  EXPECT_NEAR(cr[2].v[1], -0.6, 1e-12);
}

// Creep feed-forward: after a rise and a hold the creep would carry the scanner on upwards, so
// the drive must fall during the hold; γ = 0 gives the drives without creep; the rate comes
// from the time column (or --sample-rate-hz), and an uneven time column is refused.
TEST_F(CliFit, CompensateCreepFeedForwardLowersTheDriveDuringAHold) {
  std::string traj = "t,y\n", untimed;
  for (int i = 0; i <= 1100; ++i) {
    const double y = i <= 100 ? -0.8 + 1.2 * i / 100 : 0.4;
    traj += std::to_string(i / 1000.0) + "," + std::to_string(y) + "\n";
    untimed += std::to_string(y) + "\n";
  }
  const fs::path tf = write("hold.csv", traj), uf = write("hold.txt", untimed);
  std::string header;
  const Outcome with = run(
      {"loop", "compensate", tf, "--t-col", "1", "--creep-gamma", "0.02", "--creep-t0", "0.01"});
  ASSERT_EQ(with.exit_code, 0) << with.err;
  const auto w = parse_rows(with.out, &header);
  EXPECT_EQ(header, "t_s,y_target,x_drive,status");
  ASSERT_EQ(w.size(), 1101u);
  for (std::size_t i = 102; i < w.size(); ++i)
    EXPECT_LT(w[i].v[2], w[i - 1].v[2]) << i;
  const Outcome without = run({"loop", "compensate", tf, "--t-col", "1"});
  const auto wo = parse_rows(without.out, &header);
  ASSERT_EQ(wo.size(), 1101u);
  EXPECT_EQ(wo[1100].v[2], wo[101].v[2]);  // no creep: the hold keeps its drive
  EXPECT_LT(w[1100].v[2], wo[1100].v[2] - 0.03);
  // The creep model starts at rest at the lower saturation point, where the memory does: nothing
  // is pending there, so the first step's drive is the drive without creep.
  EXPECT_EQ(w[0].v[2], wo[0].v[2]);
  EXPECT_EQ(w[1].v[2], wo[1].v[2]);
  EXPECT_NE(w[2].v[2], wo[2].v[2]);
  std::printf("hold at 0.4: drive %.5f without creep, %.5f after 1 s with γ = 0.02\n",
              wo[1100].v[2], w[1100].v[2]);

  const Outcome rate = run({"loop", "compensate", uf, "--creep-gamma", "0.02", "--creep-t0", "0.01",
                            "--sample-rate-hz", "1000"});
  ASSERT_EQ(rate.exit_code, 0) << rate.err;
  const auto ra = parse_rows(rate.out, &header);
  ASSERT_EQ(ra.size(), 1101u);
  for (std::size_t i = 0; i < ra.size(); ++i)
    EXPECT_NEAR(ra[i].v[1], w[i].v[2], 1e-12) << i;
  const Outcome zero =
      run({"loop", "compensate", uf, "--creep-gamma", "0", "--sample-rate-hz", "1000"});
  const auto z = parse_rows(zero.out, &header);
  ASSERT_EQ(z.size(), 1101u);
  for (std::size_t i = 0; i < z.size(); ++i)
    EXPECT_EQ(z[i].v[1], wo[i].v[2]) << i;

  expect_usage_error(run({"loop", "compensate", uf, "--creep-gamma", "0.02"}),
                     {"--sample-rate-hz", "--t-col"});
  expect_usage_error(
      run({"loop", "compensate", uf, "--creep-gamma", "0.5", "--sample-rate-hz", "1000"}),
      {"--creep-gamma = 0.5", "0 … 0.2"});
  // Steps 1, 1, 1.5, 0.5, 1 ms: the mean is 1 ms, the third step (to line 4) is off by 50 %.
  std::string uneven = "0,0\n0.001,0.1\n0.002,0.2\n0.0035,0.3\n0.004,0.4\n0.005,0.5\n";
  expect_usage_error(run({"loop", "compensate", write("uneven.csv", uneven), "--t-col", "1",
                          "--y-col", "2", "--creep-gamma", "0.02"}),
                     {"uneven.csv line 4, column 1", "evenly spaced"});
}

// Loops the HCE cannot invert are refused with the reason: Crescent (even n), Bat (|y| and even
// y_power), composite; and the trajectory file is read like fit's.
TEST_F(CliFit, CompensateRefusesLoopsWithoutAUniqueDrive) {
  const fs::path t = write("t.txt", "0\n0.1\n");
  expect_usage_error(run({"loop", "compensate", "--n", "2", t}),
                     {"cannot invert", "n = 2", "Crescent"});
  expect_usage_error(run({"loop", "compensate", "--y-abs", t}), {"cannot invert", "y_abs", "Bat"});
  expect_usage_error(run({"loop", "compensate", "--y-power", "2", t}),
                     {"cannot invert", "y_power = 2", "Bat"});
  expect_usage_error(run({"loop", "compensate", "--params", "-", t}, R"({"terms":[{"loop":{}}]})"),
                     {"composite"});
  expect_usage_error(run({"loop", "compensate", write("bad.txt", "0\n0.1x\n")}),
                     {"bad.txt line 2, column 1", "not a number"});
  expect_usage_error(run({"loop", "compensate", "--start", "middle", t}), {"--start"});
}

// `spmscan loop --help` explains both commands and every option; fit's own help leaves out the
// loop parameters it does not take, compensate's lists them.
TEST_F(CliFit, HelpListsFitAndCompensateWithEveryOption) {
  const Outcome loop = run({"loop", "--help"});
  ASSERT_EQ(loop.exit_code, 0);
  for (const char* s :
       {"loop fit", "loop compensate", "--x-col", "--y-col", "--t-col", "--t-from", "--t-to",
        "--y-scale", "--model", "--no-shift", "--no-skew", "--plot", "--params-out", "--compact",
        "--start", "--creep-gamma", "--creep-t0", "--creep-horizon", "--sample-rate-hz"}) {
    EXPECT_NE(loop.out.find(s), std::string::npos) << s;
  }
  const Outcome fit = run({"loop", "fit", "--help"});
  ASSERT_EQ(fit.exit_code, 0);
  EXPECT_NE(fit.out.find("--t-from"), std::string::npos);
  EXPECT_NE(fit.out.find("mean_rel_percent"), std::string::npos);  // the output keys
  EXPECT_EQ(fit.out.find("--skew-kappa-rad"), std::string::npos);
  const Outcome comp = run({"loop", "compensate", "--help"});
  ASSERT_EQ(comp.exit_code, 0);
  EXPECT_NE(comp.out.find("--creep-gamma"), std::string::npos);
  EXPECT_NE(comp.out.find("--skew-kappa-rad"), std::string::npos);
}

}  // namespace
}  // namespace spmscan
