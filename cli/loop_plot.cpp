// loop_plot.cpp: `spmscan loop plot` — one or more loops drawn to SVG, PNG or PDF with cairo.
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "commands.hpp"
#include "family/properties.hpp"
#include "model/loop.hpp"
#include "model/properties.hpp"
#include "number_text.hpp"
#include "plot.hpp"

namespace spmscan::cli {
namespace {

struct PlotOptions {
  PlotStyle style;
  std::string out;
};

// n as superscript digits, for the equations in the subtitle.
std::string superscript(int n) {
  static const char* const digits[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  const std::string d = std::to_string(n);
  std::string s;
  for (char c : d)
    s += digits[c - '0'];
  return s;
}

// n as subscript digits, for the term index of a composite loop (2020:27).
std::string subscript(int n) {
  static const char* const digits[] = {"₀", "₁", "₂", "₃", "₄", "₅", "₆", "₇", "₈", "₉"};
  std::string s;
  for (char c : std::to_string(n))
    s += digits[c - '0'];
  return s;
}

// The equations of the 1995 loop (1995:1), when the parameters are those of that plain form.
std::string equations(const LoopParams& p) {
  LoopParams plain;
  plain.a = p.a, plain.bx = p.bx, plain.by = p.by, plain.m = p.m, plain.n = p.n;
  if (!(p == plain)) return {};
  const auto pw = [](int k) { return k == 1 ? std::string(" ") : superscript(k); };
  return "x(α) = a·cos" + pw(p.m) + "α + bx·sin" + pw(p.n) + "α,   y(α) = by·sin α   (1995:1)";
}

std::string capitalized(std::string s) {
  if (!s.empty() && s[0] >= 'a' && s[0] <= 'z') s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

// The remanence points (0, ±c): where the loop crosses x = 0.
void remanence_marks(const Curve& c, PlotCurve& pc, bool symbolic) {
  const Intercepts yi = y_intercepts(c);
  for (int i = 0; i < yi.count; ++i) {
    const bool named = symbolic && yi.count == 2;
    pc.marks.push_back(
        {MarkedPoint::Kind::kRemanence, 0.0, yi.value[i],
         named ? (i == 0 ? "(0, −c)" : "(0, c)") : "(0, " + axis_num(yi.value[i]) + ")"});
  }
}

}  // namespace

PlotCurve plain_curve(const Loop& loop) {
  const LoopParams& p = loop.params();
  PlotCurve pc{&loop, {}, {}, {}};
  const double d3 = p.dalpha3_rad, pi = std::numbers::pi;
  // σ = sin(α + Δα3) is 0 at the split points and ±1 at the saturation points (2020:23).
  const auto at = [&](double alpha) { return loop.at(alpha); };
  using K = MarkedPoint::Kind;
  // The labels follow where the points really are: a Crescent loop (n even) has both its
  // saturation points at +bx, a Bat loop both at +by.
  const auto side = [](double v, double origin, const char* name) {
    return (v < origin ? "−" : "") + std::string(name);
  };
  for (double alpha : {pi - d3, -d3}) {
    const CurvePoint<double> q = at(alpha);
    pc.marks.push_back({K::kSplit, q.x, q.y, "(" + side(q.x, p.x0, "a") + ", 0)"});
  }
  for (double alpha : {-pi / 2 - d3, pi / 2 - d3}) {
    const CurvePoint<double> q = at(alpha);
    pc.marks.push_back({K::kSaturation, q.x, q.y,
                        "(" + side(q.x, p.x0, "bx") + ", " + side(q.y, p.y0, "by") + ")"});
  }
  remanence_marks(loop, pc, true);

  auto& L = pc.legend;
  L.push_back(capitalized(loop_type_name(loop_type(p.n))) + " loop, m = " + std::to_string(p.m) +
              ", n = " + std::to_string(p.n));
  L.push_back("a = " + axis_num(p.a) + ", bx = " + axis_num(p.bx) + ", by = " + axis_num(p.by));
  std::string shifts;  // only the phase shifts that are set
  const double dalpha[] = {p.dalpha1_rad, p.dalpha2_rad, p.dalpha3_rad};
  for (int k = 0; k < 3; ++k) {
    if (dalpha[k] == 0) continue;
    shifts +=
        (shifts.empty() ? "" : ", ") + ("Δα" + std::to_string(k + 1)) + " = " + axis_num(dalpha[k]);
  }
  if (!shifts.empty()) L.push_back(shifts + " rad");
  if (p.rotation_theta_rad != 0)
    L.push_back("rotation θ = " + axis_num(p.rotation_theta_rad) + " rad");
  if (p.skew_theta_rad != 0 || p.skew_kappa_rad != 0) {
    L.push_back("skew θ = " + axis_num(p.skew_theta_rad) + ", κ = " + axis_num(p.skew_kappa_rad) +
                " rad");
  }
  if (p.x0 != 0 || p.y0 != 0)
    L.push_back("shift x0 = " + axis_num(p.x0) + ", y0 = " + axis_num(p.y0));
  if (p.y_abs) L.push_back("y = |by·sin α| (Bat)");
  if (p.y_power != 1) {
    L.push_back("y = by·sin" + superscript(p.y_power) + "α (" +
                (p.y_power % 2 == 0 ? "Bat" : "Astro") + ")");
  }
  const double c = remanence(loop);
  L.push_back(std::isfinite(c) ? "remanence c = " + axis_num(c) +
                                     ", Hy = " + axis_num(hysteresis_percent(c, p.by)) + " %"
                               : "no remanence: the loop does not cross x = 0");
  L.push_back("area S = " + axis_num(area_contour(loop)) +
              (loop_type(p.n) == LoopType::kLeaf
                   ? ", β = " + axis_num(leaf_beta(p) * 180 / std::numbers::pi) + "°"
                   : ""));
  return pc;
}

namespace {

PlotCurve composite_curve(const CompositeLoop& c) {
  PlotCurve pc{&c, {}, {}, {}};
  const Intercepts xi = x_intercepts(c);
  for (int i = 0; i < xi.count; ++i) {
    pc.marks.push_back(
        {MarkedPoint::Kind::kSplit, xi.value[i], 0.0, "(" + axis_num(xi.value[i]) + ", 0)"});
  }
  remanence_marks(c, pc, false);
  pc.legend.push_back("Composite loop, " + std::to_string(c.terms().size()) + " terms (2020:27)");
  for (std::size_t i = 0; i < c.terms().size() && i < 4; ++i) {
    const CompositeTerm& t = c.terms()[i];
    const std::string sub = subscript(static_cast<int>(i) + 1);
    const auto pw = [](int k) { return k == 1 ? std::string() : superscript(k); };
    pc.legend.push_back(axis_num(t.x_weight) + "·x" + sub + pw(t.x_power) + ", " +
                        axis_num(t.y_weight) + "·y" + sub + pw(t.y_power) +
                        ": a = " + axis_num(t.loop.a) + ", m = " + std::to_string(t.loop.m) +
                        ", n = " + std::to_string(t.loop.n));
  }
  if (c.terms().size() > 4) pc.legend.push_back("…");
  const double r = remanence(c);
  pc.legend.push_back(
      (std::isfinite(r) ? "remanence c = " + axis_num(r) : std::string("no remanence")) +
      ", area S = " + axis_num(area_contour(c)));
  return pc;
}

// "key = value" for each parameter of a family, a few per legend line.
std::vector<std::string> family_values(const FamilyCurve& c) {
  std::vector<std::string> lines;
  std::string line;
  int on_line = 0;
  for (const FamilyParam& p : c.info().params) {
    std::string v = axis_num(c.spec().get(p.key));
    if (p.kind == ParamKind::kBoolean) v = c.spec().get(p.key) != 0.0 ? "true" : "false";
    line += (line.empty() ? "" : ", ") + std::string(p.key) + " = " + v;
    if (++on_line == 3) {
      lines.push_back(line);
      line.clear();
      on_line = 0;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace

PlotCurve family_curve(const FamilyCurve& c) {
  const FamilyProperties p = family_properties(c);
  PlotCurve pc{&c, {}, {}, {}};
  using K = MarkedPoint::Kind;
  for (const AlphaPoint& q : p.corners) {
    pc.knots.push_back({q.alpha, q.x, q.y});
    pc.marks.push_back({K::kCorner, q.x, q.y, ""});
  }
  for (const AlphaPoint& q : p.split_points)
    pc.marks.push_back({K::kSplit, q.x, 0.0, "(" + axis_num(q.x) + ", 0)"});
  for (const AlphaPoint& q : {p.saturation.upper, p.saturation.lower}) {
    pc.marks.push_back(
        {K::kSaturation, q.x, q.y, "(" + axis_num(q.x) + ", " + axis_num(q.y) + ")"});
  }
  for (const AlphaPoint& q : p.remanence_points)
    pc.marks.push_back({K::kRemanence, 0.0, q.y, "(0, " + axis_num(q.y) + ")"});
  auto& L = pc.legend;
  L.push_back(capitalized(c.info().title) + " (" + c.info().equations + ")");
  for (const std::string& line : family_values(c))
    L.push_back(line);
  if (!c.spec().parts.empty()) {
    L.push_back(std::to_string(c.spec().parts.size()) + " parts: " + c.spec().parts.front().family +
                (c.spec().parts.size() > 1 ? ", …" : ""));
  }
  L.push_back(std::isfinite(p.remanence) ? "remanence c = " + axis_num(p.remanence) +
                                               ", Hy = " + axis_num(p.hysteresis_percent) + " %"
                                         : "no remanence: the loop does not cross x = 0");
  L.push_back("area S = " + axis_num(p.area_contour) +
              (p.area_closed ? " (closed form " + std::string(p.area_closed->equation) + ")" : ""));
  return pc;
}

namespace {

std::string format_of(const PlotOptions& o) {
  if (!o.style.format.empty()) return o.style.format;
  const auto dot = o.out.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : o.out.substr(dot + 1);
  if (ext == "svg" || ext == "png" || ext == "pdf") return ext;
  throw UsageError("invalid option --out = " + o.out +
                   ": allowed a file ending in .svg, .png or .pdf, or give --format");
}

}  // namespace

void add_loop_plot(CLI::App& loop, const LoopArgs& args) {
  auto o = std::make_shared<PlotOptions>();
  PlotStyle& s = o->style;
  CLI::App* sub = loop.add_subcommand("plot", "draw one or more loops to SVG, PNG or PDF");
  sub->fallthrough();
  sub->footer(
      "Several loops: repeat --params, or give a JSON array of loop objects; the flags then\n"
      "apply to every loop. The picture has axes with ticks and numbers, the ascending branch\n"
      "solid and the descending one dashed with arrows in the direction of travel (α\n"
      "increasing, counter-clockwise), the split points (±a, 0), saturation points (±bx, ±by)\n"
      "and remanence points (0, ±c) marked and labelled, and a legend with each loop's\n"
      "parameters. Composite loops mark their numeric axis crossings. A family loop (--family\n"
      "NAME, or a \"family\" object) is drawn through its corners (marked with triangles), with\n"
      "its split, saturation and remanence points as found by `spmscan loop props`.");
  sub->add_option("--out,-o", o->out, "output file (.svg, .png or .pdf), '-' for stdout")
      ->required()
      ->type_name("FILE");
  sub->add_option("--format", s.format, "svg, png or pdf [default: from the --out extension]")
      ->check(CLI::IsMember({"svg", "png", "pdf"}))
      ->type_name("FORMAT");
  sub->add_option(
      "--title", s.title,
      wrapped("heading [default: \"<Type> hysteresis loop\", or \"Hysteresis loops\"]"));
  s.x_label = "x (V)";
  s.y_label = "y (nm)";
  sub->add_option("--x-label", s.x_label, "x axis label [default \"x (V)\"]")->type_name("TEXT");
  sub->add_option("--y-label", s.y_label, "y axis label [default \"y (nm)\"]")->type_name("TEXT");
  sub->add_option("--width", s.width, "picture width in points (PNG pixels at --scale 1)")
      ->check(CLI::Range(400, 8000))
      ->capture_default_str();
  sub->add_option("--height", s.height, "picture height in points")
      ->check(CLI::Range(300, 8000))
      ->capture_default_str();
  sub->add_option("--scale", s.png_scale, "PNG pixels per point, e.g. 2 for high-density screens")
      ->check(CLI::Range(0.25, 8.0))
      ->capture_default_str();
  sub->add_option("--samples", s.samples, "points drawn per branch")
      ->check(CLI::Range(16, 100000))
      ->capture_default_str();
  sub->add_flag("!--no-marks", s.marks,
                wrapped("do not mark the split, saturation and remanence points"));
  sub->add_flag("!--no-arrows", s.arrows, "do not draw the direction arrows");
  sub->callback([o, &args] {
    PlotOptions opt = *o;
    opt.style.format = format_of(opt);
    std::vector<std::shared_ptr<const Curve>> owned;
    std::vector<PlotCurve> curves;
    std::string first_type;
    const std::vector<GivenLoop> given = args.loops();
    for (const GivenLoop& g : given) {
      owned.push_back(make_curve(g.spec));
      if (const auto* fc = dynamic_cast<const FamilyCurve*>(owned.back().get())) {
        curves.push_back(family_curve(*fc));
        if (first_type.empty()) first_type = fc->info().title;
        if (opt.style.subtitle.empty() && given.size() == 1) {
          opt.style.subtitle =
              std::string(fc->info().name) + ": " + fc->info().equations + ", " + fc->info().figure;
        }
      } else if (const auto* l = dynamic_cast<const Loop*>(owned.back().get())) {
        curves.push_back(plain_curve(*l));
        if (first_type.empty()) first_type = loop_type_name(loop_type(l->params().n));
      } else {
        curves.push_back(composite_curve(dynamic_cast<const CompositeLoop&>(*owned.back())));
      }
    }
    if (curves.size() == 1 && opt.style.subtitle.empty()) {
      if (const auto* l = dynamic_cast<const Loop*>(owned.front().get())) {
        opt.style.subtitle = equations(l->params());
      }
    }
    if (opt.style.title.empty()) {
      opt.style.title = curves.size() > 1    ? "Hysteresis loops"
                        : first_type.empty() ? "Composite hysteresis loop"
                                             : capitalized(first_type) + " hysteresis loop";
    }
    write_output(opt.out, render_plot(curves, opt.style));
  });
}

}  // namespace spmscan::cli
