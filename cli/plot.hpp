// plot.hpp: drawing loops with cairo — axes, both branches with direction arrows, marked points.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "model/curve.hpp"
#include "model/loop_params.hpp"

namespace spmscan {
class Loop;
class FamilyCurve;
}  // namespace spmscan

namespace spmscan::cli {

/// A point of a loop to mark and label, e.g. the split point (a, 0).
struct MarkedPoint {
  enum class Kind { kSplit, kSaturation, kRemanence, kCorner };
  Kind kind;          ///< decides the marker's shape
  double x, y;        ///< where, in data units
  std::string label;  ///< the text beside it, e.g. "+a" or "(bx, by)"
};

/// One loop to draw.
struct PlotCurve {
  const Curve* curve;               ///< the loop (not owned)
  std::vector<MarkedPoint> marks;   ///< split, saturation and remanence points
  std::vector<std::string> legend;  ///< legend lines: a heading, then the parameters
  /// Points with their α the drawn polyline passes exactly, in α order: a family's corners
  /// (both ends of a jump in turn), so that kinks stay sharp and jumps straight.
  std::vector<std::array<double, 3>> knots;
};

/// Measured points drawn as dots under the loops, e.g. the data a loop was fitted to. At most
/// kMaxPlotPoints are drawn, every k-th of a longer series.
struct PlotPoints {
  std::vector<double> x, y;  ///< the points, in data units (same length)
  std::string legend;        ///< its line in the legend's key, e.g. "measured, 5001 points"
};

/// Most points of a PlotPoints series drawn; a longer series is thinned evenly.
inline constexpr std::size_t kMaxPlotPoints = 20000;

/// How the picture looks and where it goes.
struct PlotStyle {
  std::string format;    ///< "svg", "png" or "pdf"
  std::string title;     ///< heading above the axes
  std::string subtitle;  ///< a smaller line under it, e.g. the loop's equations (may be empty)
  std::string x_label;   ///< text under the x axis
  std::string y_label;   ///< text beside the y axis
  int width = 1000;      ///< picture width, in points (PNG: pixels at scale 1)
  int height = 640;      ///< picture height
  double png_scale = 1;  ///< PNG pixels per point, e.g. 2 for high-density screens
  int samples = 720;     ///< points drawn per branch
  bool marks = true;     ///< draw the marked points
  bool arrows = true;    ///< draw the direction arrows
};

/// The picture of the loops, over the point series `points` if any, as the bytes of an SVG, PNG
/// or PDF file; throws std::runtime_error when cairo fails.
std::string render_plot(const std::vector<PlotCurve>& curves, const PlotStyle& style,
                        const std::vector<PlotPoints>& points = {});

/// A plain loop as `spmscan loop plot` draws it: its split, saturation and remanence points and
/// its legend (type, parameters, remanence, area); defined in loop_plot.cpp.
PlotCurve plain_curve(const Loop& loop);
/// A family loop as `spmscan loop plot` draws it: its corners, split, saturation and remanence
/// points, and a legend (family, parameters, area, remanence); defined in loop_plot.cpp.
PlotCurve family_curve(const FamilyCurve& c);

}  // namespace spmscan::cli
