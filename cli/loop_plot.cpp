// loop_plot.cpp: `spmscan loop plot` — one or more loops drawn to SVG, PNG or PDF with cairo.
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "commands.hpp"
#include "model/loop.hpp"
#include "model/properties.hpp"
#include "plot.hpp"

namespace spmscan::cli {
namespace {

struct PlotOptions {
  PlotStyle style;
  std::string out;
};

std::string num(double v) {
  char buf[32];
  // Four significant digits, but no exponent for the volts and nanometres of a real scanner.
  std::snprintf(buf, sizeof buf, std::abs(v) >= 1e4 && std::abs(v) < 1e9 ? "%.0f" : "%.4g", v);
  std::string s = buf;
  return s[0] == '-' ? "−" + s.substr(1) : s;
}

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
  if (!s.empty()) s[0] = static_cast<char>(s[0] - 'a' + 'A');
  return s;
}

// The remanence points (0, ±c): where the loop crosses x = 0.
void remanence_marks(const Curve& c, PlotCurve& pc, bool symbolic) {
  const Intercepts yi = y_intercepts(c);
  for (int i = 0; i < yi.count; ++i) {
    const bool named = symbolic && yi.count == 2;
    pc.marks.push_back({MarkedPoint::Kind::kRemanence, 0.0, yi.value[i],
                        named ? (i == 0 ? "(0, −c)" : "(0, c)") : "(0, " + num(yi.value[i]) + ")"});
  }
}

}  // namespace

PlotCurve plain_curve(const Loop& loop) {
  const LoopParams& p = loop.params();
  PlotCurve pc{&loop, {}, {}};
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
  L.push_back("a = " + num(p.a) + ", bx = " + num(p.bx) + ", by = " + num(p.by));
  std::string shifts;  // only the phase shifts that are set
  const double dalpha[] = {p.dalpha1_rad, p.dalpha2_rad, p.dalpha3_rad};
  for (int k = 0; k < 3; ++k) {
    if (dalpha[k] == 0) continue;
    shifts +=
        (shifts.empty() ? "" : ", ") + ("Δα" + std::to_string(k + 1)) + " = " + num(dalpha[k]);
  }
  if (!shifts.empty()) L.push_back(shifts + " rad");
  if (p.rotation_theta_rad != 0) L.push_back("rotation θ = " + num(p.rotation_theta_rad) + " rad");
  if (p.skew_theta_rad != 0 || p.skew_kappa_rad != 0) {
    L.push_back("skew θ = " + num(p.skew_theta_rad) + ", κ = " + num(p.skew_kappa_rad) + " rad");
  }
  if (p.x0 != 0 || p.y0 != 0) L.push_back("shift x0 = " + num(p.x0) + ", y0 = " + num(p.y0));
  if (p.y_abs) L.push_back("y = |by·sin α| (Bat)");
  if (p.y_power != 1) {
    L.push_back("y = by·sin" + superscript(p.y_power) + "α (" +
                (p.y_power % 2 == 0 ? "Bat" : "Astro") + ")");
  }
  const double c = remanence(loop);
  L.push_back(std::isfinite(c)
                  ? "remanence c = " + num(c) + ", Hy = " + num(hysteresis_percent(c, p.by)) + " %"
                  : "no remanence: the loop does not cross x = 0");
  L.push_back("area S = " + num(area_contour(loop)) +
              (loop_type(p.n) == LoopType::kLeaf
                   ? ", β = " + num(leaf_beta(p) * 180 / std::numbers::pi) + "°"
                   : ""));
  return pc;
}

namespace {

PlotCurve composite_curve(const CompositeLoop& c) {
  PlotCurve pc{&c, {}, {}};
  const Intercepts xi = x_intercepts(c);
  for (int i = 0; i < xi.count; ++i) {
    pc.marks.push_back(
        {MarkedPoint::Kind::kSplit, xi.value[i], 0.0, "(" + num(xi.value[i]) + ", 0)"});
  }
  remanence_marks(c, pc, false);
  pc.legend.push_back("Composite loop, " + std::to_string(c.terms().size()) + " terms (2020:27)");
  for (std::size_t i = 0; i < c.terms().size() && i < 4; ++i) {
    const CompositeTerm& t = c.terms()[i];
    const std::string sub = subscript(static_cast<int>(i) + 1);
    const auto pw = [](int k) { return k == 1 ? std::string() : superscript(k); };
    pc.legend.push_back(num(t.x_weight) + "·x" + sub + pw(t.x_power) + ", " + num(t.y_weight) +
                        "·y" + sub + pw(t.y_power) + ": a = " + num(t.loop.a) +
                        ", m = " + std::to_string(t.loop.m) + ", n = " + std::to_string(t.loop.n));
  }
  if (c.terms().size() > 4) pc.legend.push_back("…");
  const double r = remanence(c);
  pc.legend.push_back((std::isfinite(r) ? "remanence c = " + num(r) : std::string("no remanence")) +
                      ", area S = " + num(area_contour(c)));
  return pc;
}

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
      "parameters. Composite loops mark their numeric axis crossings.");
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
    std::vector<std::unique_ptr<Curve>> owned;
    std::vector<PlotCurve> curves;
    std::string first_type;
    for (const GivenLoop& g : args.loops()) {
      owned.push_back(make_curve(g.spec));
      if (const auto* l = dynamic_cast<const Loop*>(owned.back().get())) {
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
