// loop_sample.cpp: `spmscan loop sample` — points x(α), y(α) of a loop as CSV or JSON.
#include <cmath>
#include <memory>
#include <numbers>

#include "commands.hpp"
#include "model/param_check.hpp"

namespace spmscan::cli {
namespace {

constexpr int kMaxPoints = 10'000'000;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct SampleOptions {
  int count = 0;
  double step_rad = 0.0;
  std::string branch;  // empty: the whole loop
  std::string format;  // empty: from the extension of out, else csv
  std::string out = "-";
  CLI::Option* count_opt = nullptr;
  CLI::Option* step_opt = nullptr;
};

// The α of every point: a whole loop is periodic, so its last point stops short of the first
// one; a branch is an open arc of π, so both its ends (−by and +by) are included.
std::vector<double> sample_alphas(const Curve& c, const SampleOptions& o) {
  const bool whole = o.branch.empty();
  const double start =
      c.branch_start(o.branch == "descending" ? Branch::kDescending : Branch::kAscending);
  const double span = whole ? kTwoPi : std::numbers::pi;
  std::vector<double> alphas;
  if (o.step_opt->count() > 0) {
    const double n =
        whole ? std::ceil(span / o.step_rad - 1e-9) : std::floor(span / o.step_rad + 1e-9) + 1.0;
    if (n > kMaxPoints) {
      throw UsageError("invalid option --step-rad = " + nlohmann::json(o.step_rad).dump() +
                       ": allowed a step giving at most 10000000 points");
    }
    for (int i = 0; i < static_cast<int>(n); ++i)
      alphas.push_back(start + i * o.step_rad);
    return alphas;
  }
  const int n = o.count_opt->count() > 0 ? o.count : (whole ? 360 : 181);
  if (!whole && n < 2) {
    throw UsageError("invalid option --count = " + std::to_string(n) +
                     ": allowed 2 … 10000000 for one branch (both ends are included)");
  }
  for (int i = 0; i < n; ++i) {
    alphas.push_back(start + span * i / (whole ? n : n - 1));
  }
  return alphas;
}

std::string csv(const Curve& c, const std::vector<double>& alphas) {
  std::string s = "alpha_rad,x,y\n";
  for (double a : alphas) {
    const CurvePoint<double> p = c.at(a);
    s += check::num(a) + "," + check::num(p.x) + "," + check::num(p.y) + "\n";
  }
  return s;
}

std::string json_text(const Curve& c, const std::vector<double>& alphas, const GivenLoop& g,
                      const std::string& branch) {
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (double a : alphas) {
    const CurvePoint<double> p = c.at(a);
    points.push_back({{"alpha_rad", a}, {"x", p.x}, {"y", p.y}});
  }
  nlohmann::ordered_json j;
  j["params"] = to_json(g.spec);
  j["branch"] = branch.empty() ? "both" : branch;
  j["count"] = alphas.size();
  j["points"] = std::move(points);
  return j.dump(2) + "\n";
}

std::string format_of(const SampleOptions& o) {
  if (!o.format.empty()) return o.format;
  const auto dot = o.out.rfind('.');
  if (o.out != "-" && dot != std::string::npos && o.out.substr(dot) == ".json") return "json";
  return "csv";
}

}  // namespace

void add_loop_sample(CLI::App& loop, const LoopArgs& args) {
  auto o = std::make_shared<SampleOptions>();
  CLI::App* sub = loop.add_subcommand("sample", "points x(α), y(α) of the loop, as CSV or JSON");
  sub->fallthrough();
  sub->footer(
      "The whole loop starts where the ascending branch does, at (−bx, −by), and runs\n"
      "counter-clockwise over 2π of α; the last point stops short of the first, so the points\n"
      "are periodic. One branch (--branch) spans π of α and includes both ends (y = ±by).\n"
      "With --step-rad the points are α0, α0 + h, … (whole loop: below α0 + 2π; branch: up to\n"
      "α0 + π). Numbers are printed in their shortest form that reads back exactly.");
  o->count_opt = sub->add_option("--count", o->count,
                                 wrapped("number of points, evenly spaced in α [default 360 for "
                                         "the whole loop, 181 for one branch]"))
                     ->check(CLI::Range(1, kMaxPoints))
                     ->type_name("N");
  o->step_opt = sub->add_option("--step-rad", o->step_rad,
                                "spacing of the points in α (rad), instead of --count")
                    ->check(CLI::PositiveNumber)
                    ->type_name("RAD")
                    ->excludes(o->count_opt);
  sub->add_option("--branch", o->branch,
                  wrapped("only one branch: ascending (the lower one, y from −by up to +by) or "
                          "descending (the upper one, y from +by down to −by)"))
      ->check(CLI::IsMember({"ascending", "descending"}))
      ->type_name("BRANCH");
  sub->add_option("--format", o->format,
                  wrapped("csv (header alpha_rad,x,y) or json {params, branch, count, points: "
                          "[{alpha_rad, x, y}]} [default: json for an --out ending in .json, "
                          "else csv]"))
      ->check(CLI::IsMember({"csv", "json"}))
      ->type_name("FORMAT");
  sub->add_option("--out,-o", o->out, "output file, '-' for stdout [default -]")->type_name("FILE");
  sub->callback([o, &args] {
    const GivenLoop g = args.one_loop("sample");
    const std::shared_ptr<const Curve> c = make_curve(g.spec);
    const std::vector<double> alphas = sample_alphas(*c, *o);
    write_output(o->out,
                 format_of(*o) == "json" ? json_text(*c, alphas, g, o->branch) : csv(*c, alphas));
  });
}

}  // namespace spmscan::cli
