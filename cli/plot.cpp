// plot.cpp: the loop picture — cairo surfaces, nice ticks, branches, arrows, dots, legend.
#include "plot.hpp"
#include "number_text.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>

namespace spmscan::cli {
namespace {

struct Rgb {
  double r, g, b;
};
// Tableau-10: distinct in hue and in lightness, so loops stay apart in print and for most
// colour-blind readers.
constexpr Rgb kPalette[] = {{0.122, 0.467, 0.706}, {0.839, 0.153, 0.157}, {0.173, 0.627, 0.173},
                            {0.580, 0.404, 0.741}, {1.000, 0.498, 0.055}, {0.549, 0.337, 0.294},
                            {0.890, 0.467, 0.761}, {0.090, 0.745, 0.812}};
constexpr Rgb kInk{0.13, 0.13, 0.13};
constexpr Rgb kGrid{0.90, 0.90, 0.90};
constexpr Rgb kZeroAxis{0.55, 0.55, 0.55};
constexpr double kDescendingDash[] = {7.0, 4.0};
// Measured points: neutral tones, so that the loops drawn over them keep their colours.
constexpr Rgb kDotPalette[] = {{0.40, 0.40, 0.40}, {0.85, 0.55, 0.15}, {0.45, 0.65, 0.45}};
constexpr double kDotAlpha = 0.5;
constexpr double kDotRadius = 2.0;
constexpr const char* kFont = "DejaVu Sans";

void set(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}
Rgb darker(Rgb c) {
  return {c.r * 0.7, c.g * 0.7, c.b * 0.7};
}

void font(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// Text with its anchor at (x, y): ax = 0 left, 0.5 centre, 1 right; ay likewise from the top,
// measured on the font's ascent so that lines of different content align.
void text(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay) {
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  cairo_move_to(cr, x - ax * text_width(cr, s), y + fe.ascent * (1.0 - ay) - 0.15 * fe.ascent);
  cairo_show_text(cr, s.c_str());
}

// A tick step of 1, 2 or 5 times a power of ten giving about `target` intervals (Heckbert).
double nice_step(double range, int target) {
  const double raw = range / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
}

// A tick number with as many decimals as the step needs, and a true minus sign; one format per
// axis, so the labels line up.
std::string tick_text(double v, double step) {
  if (std::abs(v) < step * 1e-9) v = 0.0;
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[48];
  if (step < 1e-6 || step >= 1e7) {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  } else {
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  }
  return with_true_minus(buf);
}

// An axis over the padded data range; the ticks are the multiples of `step` inside it, so the
// loop fills the frame instead of being shrunk to the next round number.
struct Axis {
  double lo, hi, step;
  double first_tick() const { return std::ceil(lo / step - 1e-9) * step; }
  static Axis fit(double lo, double hi) {
    if (!(hi > lo)) {  // a degenerate range: widen it around its value
      const double w = std::max(std::abs(lo) * 0.1, 1.0);
      lo -= w;
      hi += w;
    }
    const double pad = 0.09 * (hi - lo);  // room for the labels of the extreme points
    return {lo - pad, hi + pad, nice_step(hi - lo + 2 * pad, 7)};
  }
};

// Data to page coordinates inside the plot box.
struct Frame {
  double left, top, right, bottom;
  Axis x, y;
  double px(double v) const { return left + (v - x.lo) / (x.hi - x.lo) * (right - left); }
  double py(double v) const { return bottom - (v - y.lo) / (y.hi - y.lo) * (bottom - top); }
};

struct Pt {
  double x, y;
};

// One branch, α from its start over π, through the knots that lie inside it.
std::vector<Pt> branch_polyline(const PlotCurve& pc, Branch b, int samples, const Frame& f) {
  const Curve& c = *pc.curve;
  const double a0 = c.branch_start(b), pi = std::numbers::pi;
  std::vector<std::array<double, 3>> inside;  // knots as offsets from a0 in (0, π)
  for (const auto& k : pc.knots) {
    const double d = std::fmod(std::fmod(k[0] - a0, 2 * pi) + 2 * pi, 2 * pi);
    if (d > 0.0 && d < pi) inside.push_back({d, k[1], k[2]});
  }
  std::stable_sort(inside.begin(), inside.end(),
                   [](const auto& u, const auto& v) { return u[0] < v[0]; });
  std::vector<Pt> pts;
  std::size_t next = 0;
  for (int i = 0; i <= samples; ++i) {
    const double d = pi * i / samples;
    for (; next < inside.size() && inside[next][0] < d; ++next)
      pts.push_back({f.px(inside[next][1]), f.py(inside[next][2])});
    const CurvePoint<double> p = c.at(a0 + d);
    pts.push_back({f.px(p.x), f.py(p.y)});
  }
  return pts;
}

void stroke_polyline(cairo_t* cr, const std::vector<Pt>& pts) {
  cairo_move_to(cr, pts[0].x, pts[0].y);
  for (std::size_t i = 1; i < pts.size(); ++i)
    cairo_line_to(cr, pts[i].x, pts[i].y);
  cairo_stroke(cr);
}

// A filled arrowhead centred on the polyline at fraction `at` of its length, pointing along it.
void arrow(cairo_t* cr, const std::vector<Pt>& pts, double at) {
  std::vector<double> len(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    len[i] = len[i - 1] + std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
  }
  if (len.back() < 30.0) return;  // too short to carry an arrow
  const std::size_t i = std::upper_bound(len.begin(), len.end(), at * len.back()) - len.begin();
  const std::size_t a = std::min(i, pts.size() - 1) - 1, b = std::min(a + 3, pts.size() - 1);
  double dx = pts[b].x - pts[a].x, dy = pts[b].y - pts[a].y;
  const double d = std::hypot(dx, dy);
  if (d == 0.0) return;
  dx /= d;
  dy /= d;
  const double L = 13.0, W = 5.5, cx = pts[a].x, cy = pts[a].y;
  cairo_move_to(cr, cx + dx * L / 2, cy + dy * L / 2);
  cairo_line_to(cr, cx - dx * L / 2 - dy * W, cy - dy * L / 2 + dx * W);
  cairo_line_to(cr, cx - dx * L / 3, cy - dy * L / 3);
  cairo_line_to(cr, cx - dx * L / 2 + dy * W, cy - dy * L / 2 - dx * W);
  cairo_close_path(cr);
  cairo_fill(cr);
}

// The shape of a marked point: circle split, square saturation, diamond remanence.
void marker_path(cairo_t* cr, MarkedPoint::Kind k, double x, double y) {
  const double r = 5.0;
  cairo_new_path(cr);  // else the arc would join the end of the last text drawn
  switch (k) {
    case MarkedPoint::Kind::kSplit:
      cairo_arc(cr, x, y, r, 0, 2 * std::numbers::pi);
      break;
    case MarkedPoint::Kind::kSaturation:
      cairo_rectangle(cr, x - r, y - r, 2 * r, 2 * r);
      break;
    case MarkedPoint::Kind::kRemanence:
      cairo_move_to(cr, x, y - 1.35 * r);
      cairo_line_to(cr, x + 1.35 * r, y);
      cairo_line_to(cr, x, y + 1.35 * r);
      cairo_line_to(cr, x - 1.35 * r, y);
      cairo_close_path(cr);
      break;
    case MarkedPoint::Kind::kCorner:
      cairo_move_to(cr, x, y - 0.8 * r);
      cairo_line_to(cr, x + 0.8 * r, y + 0.6 * r);
      cairo_line_to(cr, x - 0.8 * r, y + 0.6 * r);
      cairo_close_path(cr);
      break;
  }
}

void marker(cairo_t* cr, MarkedPoint::Kind k, double x, double y, Rgb c) {
  marker_path(cr, k, x, y);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill_preserve(cr);
  set(cr, c);
  cairo_set_line_width(cr, 2.0);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_stroke(cr);
}

// A point series as one path of small discs, filled once: where dots overlap the tone stays the
// same, so a dense series reads as a band rather than a blot.
void dots(cairo_t* cr, const PlotPoints& p, std::size_t index, const Frame& f) {
  const std::size_t n = std::min(p.x.size(), p.y.size());
  const std::size_t stride = std::max<std::size_t>(1, (n + kMaxPlotPoints - 1) / kMaxPlotPoints);
  cairo_new_path(cr);
  for (std::size_t i = 0; i < n; i += stride) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, f.px(p.x[i]), f.py(p.y[i]), kDotRadius, 0, 2 * std::numbers::pi);
  }
  set(cr, kDotPalette[index % std::size(kDotPalette)], kDotAlpha);
  cairo_fill(cr);
}

struct Box {
  double x0, y0, x1, y1;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// Places the labels of the marked points so that they do not cover each other or a marker.
class Labels {
 public:
  explicit Labels(const Frame& f) : f_(f) {}
  /// Keeps labels off a marker at p.
  void block(Pt p) { taken_.push_back({p.x - 7, p.y - 7, p.x + 7, p.y + 7}); }
  /// Draws `label` beside `at`: first diagonally away from the loop's centre, so it lands
  /// outside the loop; on an axis through the centre, on the side the curve leaves free. Other
  /// corners and a wider gap are tried when that place is taken; a label that fits nowhere, or
  /// that another loop already wrote at the same point, is left out (the marker stays).
  void place(cairo_t* cr, const std::string& label, Pt at, Pt centre) {
    for (const auto& [text_done, p] : done_) {
      if (text_done == label && std::hypot(p.x - at.x, p.y - at.y) < 4.0) return;
    }
    const double dx = at.x - centre.x, dy = at.y - centre.y, tol = 2.0;
    double hx = dx > tol ? 1 : dx < -tol ? -1 : 0, vy = dy > tol ? 1 : dy < -tol ? -1 : 0;
    if (hx == 0) hx = vy;  // (0, +c) sits above the centre (vy < 0): label to the left
    if (vy == 0) vy = hx;  // (+a, 0) sits right of the centre: label below
    const double w = text_width(cr, label), h = 12.0;
    const double tries[][3] = {{hx, vy, 9},  {hx, -vy, 9},  {-hx, vy, 9},  {-hx, -vy, 9},
                               {hx, vy, 22}, {hx, -vy, 22}, {-hx, vy, 22}, {-hx, -vy, 22}};
    for (const auto& t : tries) {
      double x = at.x + t[0] * t[2] - (t[0] < 0 ? w : 0);
      double y = at.y + t[1] * t[2] - (t[1] < 0 ? h : 0);
      x = std::clamp(x, f_.left + 3, f_.right - w - 3);
      y = std::clamp(y, f_.top + 3, f_.bottom - h - 3);
      const Box box{x - 1, y - 1, x + w + 1, y + h + 1};
      if (std::any_of(taken_.begin(), taken_.end(),
                      [&](const Box& b) { return b.overlaps(box); })) {
        continue;
      }
      text(cr, label, x, y, 0.0, 0.0);
      taken_.push_back(box);
      done_.emplace_back(label, at);
      return;
    }
  }

 private:
  const Frame& f_;
  std::vector<Box> taken_;
  std::vector<std::pair<std::string, Pt>> done_;
};

// The width of the widest y tick label, which decides the left margin and the y label's place.
double widest_y_tick(cairo_t* cr, const Axis& y) {
  font(cr, 12.5);
  double w = 0.0;
  for (int i = 0;; ++i) {
    const double v = y.first_tick() + i * y.step;
    if (v > y.hi + y.step * 1e-6) break;
    w = std::max(w, text_width(cr, tick_text(v, y.step)));
  }
  return w;
}

void axes(cairo_t* cr, const Frame& f, const PlotStyle& s) {
  cairo_set_line_width(cr, 1.0);
  font(cr, 12.5);
  for (int pass = 0; pass < 2; ++pass) {  // grid first, so the frame and zero lines stay on top
    for (int i = 0;; ++i) {  // by index: repeated += step would drift off the round values
      const double v = f.x.first_tick() + i * f.x.step;
      if (v > f.x.hi + f.x.step * 1e-6) break;
      const double X = std::round(f.px(v)) + 0.5;
      if (pass == 0) {
        set(cr, std::abs(v) < f.x.step * 1e-6 ? kZeroAxis : kGrid);
        cairo_move_to(cr, X, f.top);
        cairo_line_to(cr, X, f.bottom);
        cairo_stroke(cr);
      } else {
        set(cr, kInk);
        cairo_move_to(cr, X, f.bottom);
        cairo_line_to(cr, X, f.bottom + 5);
        cairo_stroke(cr);
        text(cr, tick_text(v, f.x.step), X, f.bottom + 9, 0.5, 0.0);
      }
    }
    for (int i = 0;; ++i) {  // by index: repeated += step would drift off the round values
      const double v = f.y.first_tick() + i * f.y.step;
      if (v > f.y.hi + f.y.step * 1e-6) break;
      const double Y = std::round(f.py(v)) + 0.5;
      if (pass == 0) {
        set(cr, std::abs(v) < f.y.step * 1e-6 ? kZeroAxis : kGrid);
        cairo_move_to(cr, f.left, Y);
        cairo_line_to(cr, f.right, Y);
        cairo_stroke(cr);
      } else {
        set(cr, kInk);
        cairo_move_to(cr, f.left - 5, Y);
        cairo_line_to(cr, f.left, Y);
        cairo_stroke(cr);
        text(cr, tick_text(v, f.y.step), f.left - 9, Y, 1.0, 0.5);
      }
    }
  }
  set(cr, kInk);
  cairo_rectangle(cr, std::round(f.left) + 0.5, std::round(f.top) + 0.5,
                  std::round(f.right - f.left), std::round(f.bottom - f.top));
  cairo_stroke(cr);
  font(cr, 14.0);
  text(cr, s.x_label, (f.left + f.right) / 2, f.bottom + 32, 0.5, 0.0);
  cairo_save(cr);
  cairo_translate(cr, f.left - 22 - widest_y_tick(cr, f.y), (f.top + f.bottom) / 2);
  cairo_rotate(cr, -std::numbers::pi / 2);
  text(cr, s.y_label, 0, 0, 0.5, 0.0);
  cairo_restore(cr);
}

// The sample of a branch style for the legend: a short solid or dashed line with an arrow.
void legend_line(cairo_t* cr, double x, double y, Rgb c, bool dashed) {
  set(cr, c);
  cairo_set_line_width(cr, 2.2);
  cairo_set_dash(cr, dashed ? kDescendingDash : nullptr, dashed ? 2 : 0, 0);
  cairo_move_to(cr, x, y);
  cairo_line_to(cr, x + 34, y);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
  arrow(cr, {{x, y}, {x + 17, y}, {x + 34, y}, {x + 35, y}}, 0.55);
}

// t broken at spaces into pieces no wider than room at the font size (a single word wider
// than room stays one piece, to be shrunk).
std::vector<std::string> wrap_to_width(cairo_t* cr, const std::string& t, double size, bool bold,
                                       double room) {
  font(cr, size, bold);
  std::vector<std::string> out;
  std::string cur;
  std::size_t i = 0;
  while (i <= t.size()) {
    const std::size_t j = std::min(t.find(' ', i), t.size());
    const std::string word = t.substr(i, j - i);
    const std::string next = cur.empty() ? word : cur + " " + word;
    if (!cur.empty() && text_width(cr, next) > room) {
      out.push_back(cur);
      cur = word;
    } else {
      cur = next;
    }
    i = j + 1;
  }
  if (!cur.empty() || out.empty()) out.push_back(cur);
  return out;
}

constexpr double kLegendLine = 17.0, kLegendPad = 12.0;  // legend line pitch and panel margin

// Sets the font at `size`, shrunk so that t fits `room` (a line must not overflow the panel).
void fit_font(cairo_t* cr, const std::string& t, double size, bool bold, double room) {
  font(cr, size, bold);
  const double w = text_width(cr, t);
  if (w > room) font(cr, size * room / w, bold);
}

// Each curve's legend lines from y on, in its colour: a swatch and the heading, then the
// parameters. Returns the y below them.
double legend_curves(cairo_t* cr, const std::vector<PlotCurve>& curves, double x0, double y,
                     double width) {
  const double pad = kLegendPad;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const Rgb c = kPalette[i % std::size(kPalette)];
    const auto& lines = curves[i].legend;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const double indent = 24.0;
      if (k == 0) {
        set(cr, c);
        cairo_rectangle(cr, x0 + pad, y + 2, 14, 10);
        cairo_fill(cr);
      }
      set(cr, k == 0 ? darker(c) : kInk);
      // A long heading (a family's title) wraps at spaces rather than shrinking out of
      // legibility; the parameter lines shrink to fit.
      const double size = k == 0 ? 13.5 : 12.5, room = width - 2 * pad - indent;
      const std::vector<std::string> pieces =
          k == 0 ? wrap_to_width(cr, lines[k], size, true, room) : std::vector{lines[k]};
      for (const std::string& piece : pieces) {
        fit_font(cr, piece, size, k == 0, room);
        text(cr, piece, x0 + pad + indent, y, 0.0, 0.0);
        y += kLegendLine;
      }
    }
    y += 8;
  }
  return y;
}

// The key's line for each series of measured points: three dots of its tone and its name.
double legend_points(cairo_t* cr, const std::vector<PlotPoints>& points, double x0, double y,
                     double width) {
  const double pad = kLegendPad;
  for (std::size_t k = 0; k < points.size(); ++k) {  // three dots of the series' tone
    cairo_new_path(cr);
    for (int d = 0; d < 3; ++d) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, x0 + pad + 7 + 10 * d, y + 6, 2.4, 0, 2 * std::numbers::pi);
    }
    set(cr, kDotPalette[k % std::size(kDotPalette)], 0.8);
    cairo_fill(cr);
    set(cr, kInk);
    fit_font(cr, points[k].legend, 12.5, false, width - 2 * pad - 44);
    text(cr, points[k].legend, x0 + pad + 44, y + 6, 0.0, 0.5);
    y += kLegendLine + 2;
  }
  return y;
}

// The key to the line styles and markers, in neutral ink (corners only when a curve has one).
double legend_styles(cairo_t* cr, const std::vector<PlotCurve>& curves, const PlotStyle& s,
                     double x0, double y, double width) {
  const double pad = kLegendPad;
  const Rgb key{0.35, 0.35, 0.35};
  const struct {
    const char* text;
    int kind;  // −2 ascending line, −1 descending line, else a MarkedPoint::Kind
  } items[] = {{"ascending branch (α increasing)", -2},
               {"descending branch", -1},
               {"split point (±a, 0)", 0},
               {"saturation point (±bx, ±by)", 1},
               {"remanence point (0, ±c)", 2},
               {"corner (kink or end of a jump)", 3}};
  const bool corners = std::any_of(curves.begin(), curves.end(), [](const PlotCurve& c) {
    return std::any_of(c.marks.begin(), c.marks.end(),
                       [](const MarkedPoint& m) { return m.kind == MarkedPoint::Kind::kCorner; });
  });
  for (const auto& it : items) {
    if (it.kind == 3 && !corners) continue;
    if (it.kind < 0) {
      legend_line(cr, x0 + pad, y + 6, key, it.kind == -1);
    } else if (s.marks) {
      marker(cr, static_cast<MarkedPoint::Kind>(it.kind), x0 + pad + 17, y + 6, key);
    } else {
      continue;
    }
    set(cr, kInk);
    fit_font(cr, it.text, 12.5, false, width - 2 * pad - 44);
    text(cr, it.text, x0 + pad + 44, y + 6, 0.0, 0.5);
    y += kLegendLine + 2;
  }
  return y;
}

// The legend panel at (x0, y0): the curves, a rule, the key; framed.
void legend(cairo_t* cr, const std::vector<PlotCurve>& curves,
            const std::vector<PlotPoints>& points, const PlotStyle& s, double x0, double y0,
            double width) {
  const double pad = kLegendPad;
  double y = legend_curves(cr, curves, x0, y0 + pad, width);
  y += 4;
  set(cr, kGrid);
  cairo_set_line_width(cr, 1.0);
  cairo_move_to(cr, x0 + pad, y);
  cairo_line_to(cr, x0 + width - pad, y);
  cairo_stroke(cr);
  y += 12;
  y = legend_points(cr, points, x0, y, width);
  y = legend_styles(cr, curves, s, x0, y, width);
  set(cr, {0.8, 0.8, 0.8});
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, std::round(x0) + 0.5, std::round(y0) + 0.5, std::round(width),
                  std::round(y + pad - y0));
  cairo_stroke(cr);
}

// The data range of every branch, every marked point and every measured point.
std::array<double, 4> data_range(const std::vector<PlotCurve>& curves,
                                 const std::vector<PlotPoints>& points, const PlotStyle& s) {
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  auto extend = [&](double x, double y) {
    xlo = std::min(xlo, x), xhi = std::max(xhi, x), ylo = std::min(ylo, y), yhi = std::max(yhi, y);
  };
  for (const auto& c : curves) {
    for (int i = 0; i < 4 * s.samples; ++i) {
      const CurvePoint<double> p = c.curve->at(std::numbers::pi * i / (2.0 * s.samples));
      extend(p.x, p.y);
    }
    for (const auto& m : c.marks)
      extend(m.x, m.y);
  }
  for (const auto& p : points) {
    for (std::size_t i = 0; i < std::min(p.x.size(), p.y.size()); ++i)
      extend(p.x[i], p.y[i]);
  }
  return {xlo, xhi, ylo, yhi};
}

// The title and subtitle, centred over the frame.
void titles(cairo_t* cr, const Frame& f, const PlotStyle& s) {
  set(cr, kInk);
  font(cr, 18.0, true);
  text(cr, s.title, (f.left + s.width - 16.0) / 2, s.subtitle.empty() ? 18.0 : 10.0, 0.5, 0.0);
  if (!s.subtitle.empty()) {
    set(cr, {0.35, 0.35, 0.35});
    font(cr, 13.0);
    text(cr, s.subtitle, (f.left + s.width - 16.0) / 2, 34.0, 0.5, 0.0);
  }
}

// Both branches of every curve: ascending solid, descending dashed, with direction arrows.
void branches(cairo_t* cr, const std::vector<PlotCurve>& curves, bool over_data, const PlotStyle& s,
              const Frame& f) {
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const Rgb c = kPalette[i % std::size(kPalette)];
    for (Branch b : {Branch::kDescending, Branch::kAscending}) {
      const auto pts = branch_polyline(curves[i], b, s.samples, f);
      const bool dashed = b == Branch::kDescending;
      set(cr, c);
      cairo_set_line_width(cr, over_data ? 1.8 : 2.2);  // thinner over data: it shows
      cairo_set_dash(cr, dashed ? kDescendingDash : nullptr, dashed ? 2 : 0, 0);
      stroke_polyline(cr, pts);
      cairo_set_dash(cr, nullptr, 0, 0);
      if (s.arrows) {
        arrow(cr, pts, 0.22);
        arrow(cr, pts, 0.78);
      }
    }
  }
}

// Every curve's marked points with their labels, placed away from the marks and the curve's
// centre.
void marks(cairo_t* cr, const std::vector<PlotCurve>& curves, const Frame& f) {
  Labels labels(f);
  for (const auto& c : curves) {
    for (const auto& m : c.marks)
      labels.block({f.px(m.x), f.py(m.y)});
  }
  font(cr, 12.5);
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const Rgb c = kPalette[i % std::size(kPalette)];
    double cx = 0, cy = 0;
    for (const auto& m : curves[i].marks) {
      cx += m.x;
      cy += m.y;
    }
    const auto n = static_cast<double>(std::max<std::size_t>(curves[i].marks.size(), 1));
    const Pt centre{f.px(cx / n), f.py(cy / n)};
    for (const auto& m : curves[i].marks) {
      marker(cr, m.kind, f.px(m.x), f.py(m.y), c);
      set(cr, darker(c));
      if (!m.label.empty()) labels.place(cr, m.label, {f.px(m.x), f.py(m.y)}, centre);
    }
  }
}

void draw(cairo_t* cr, const std::vector<PlotCurve>& curves, const std::vector<PlotPoints>& points,
          const PlotStyle& s) {
  const double W = s.width, H = s.height;
  const double legend_w = std::clamp(W * 0.3, 220.0, 320.0);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const auto [xlo, xhi, ylo, yhi] = data_range(curves, points, s);
  const Axis ax = Axis::fit(xlo, xhi), ay = Axis::fit(ylo, yhi);
  const double left = std::max(84.0, widest_y_tick(cr, ay) + 44.0);
  Frame f{left, 62.0, W - legend_w - 28.0, H - 62.0, ax, ay};
  titles(cr, f, s);
  axes(cr, f, s);

  cairo_save(cr);
  cairo_rectangle(cr, f.left, f.top, f.right - f.left, f.bottom - f.top);
  cairo_clip(cr);
  for (std::size_t k = 0; k < points.size(); ++k)
    dots(cr, points[k], k, f);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  branches(cr, curves, !points.empty(), s, f);
  if (s.marks) marks(cr, curves, f);
  cairo_restore(cr);
  legend(cr, curves, points, s, f.right + 20.0, f.top, legend_w);
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

void check(cairo_status_t st) {
  if (st != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("cairo: ") + cairo_status_to_string(st));
  }
}

}  // namespace

std::string render_plot(const std::vector<PlotCurve>& curves, const PlotStyle& style,
                        const std::vector<PlotPoints>& points) {
  std::string bytes;
  Surface surface;
  if (style.format == "svg") {
    surface.reset(cairo_svg_surface_create_for_stream(append, &bytes, style.width, style.height));
    cairo_svg_surface_set_document_unit(surface.get(), CAIRO_SVG_UNIT_PX);
  } else if (style.format == "pdf") {
    surface.reset(cairo_pdf_surface_create_for_stream(append, &bytes, style.width, style.height));
  } else {
    surface.reset(cairo_image_surface_create(
        CAIRO_FORMAT_ARGB32, static_cast<int>(std::lround(style.width * style.png_scale)),
        static_cast<int>(std::lround(style.height * style.png_scale))));
  }
  check(cairo_surface_status(surface.get()));
  {
    Context cr(cairo_create(surface.get()));
    if (style.format == "png") cairo_scale(cr.get(), style.png_scale, style.png_scale);
    draw(cr.get(), curves, points, style);
    check(cairo_status(cr.get()));
  }
  if (style.format == "png") {
    check(cairo_surface_write_to_png_stream(surface.get(), append, &bytes));
  }
  cairo_surface_finish(surface.get());  // vector surfaces write their last bytes here
  check(cairo_surface_status(surface.get()));
  return bytes;
}

}  // namespace spmscan::cli
