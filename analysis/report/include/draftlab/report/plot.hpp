#pragma once
// A small, generic 2-D plot: scatter series with optional joining lines, shaded bands
// (confidence or prediction bounds), axes with ticks and labels, a legend. Described as
// plain values, painted by Qt (QPainter) into PNG or SVG. Painting needs a QGuiApplication
// for fonts: construct a draftlab::report::GuiSession first (gui.hpp).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

class QPainter;
class QRectF;

namespace draftlab::report {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

// The Okabe-Ito palette (Okabe & Ito 2008, "Color Universal Design"): eight colours that
// stay distinct for colour-blind readers. palette(0) is orange, then sky blue, bluish green,
// blue, vermillion, reddish purple, yellow, black; it cycles after eight.
Rgb palette(std::size_t index);

enum class Marker { none, circle, square, triangle, diamond, cross };
enum class Stroke { none, solid, dashed, dotted };

struct Series {
  std::string label;  // legend entry; empty keeps the series out of the legend
  std::vector<double> x, y;
  Rgb colour;
  Marker marker = Marker::circle;
  bool filled = true;          // open markers tell a second data set apart in the same colour
  Stroke line = Stroke::none;  // joins the points in the order given; a NaN breaks the line
  double marker_size_px = 7.0;
  double line_width_px = 1.6;
  // Half-length of a vertical error bar at each point (y - e to y + e); empty: no bars. The
  // axis range takes the bars in, so none is cut.
  std::vector<double> y_error;
};

// A shaded region between low(x) and high(x), drawn under the series.
struct Band {
  std::string label;
  std::vector<double> x, low, high;
  Rgb colour;
  double opacity = 0.18;
  Stroke edge = Stroke::none;  // outline of the two bounds
};

struct Axis {
  std::string label;
  std::optional<double> min, max;  // unset: the data's range, widened to whole ticks
  std::vector<double> ticks;       // empty: chosen by nice_ticks
};

// best: the inside corner that covers the fewest points and line samples.
enum class LegendPlace { top_left, top_right, bottom_left, bottom_right, best, outside_right, none };

// A straight reference line across the whole plot area, y = intercept + slope x (the 1:1 line).
struct Reference {
  std::string label;
  double intercept = 0.0, slope = 1.0;
  Rgb colour{90, 90, 90};
  Stroke line = Stroke::dashed;
};

struct Plot {
  std::string title;
  Axis x, y;
  std::vector<Band> bands;
  std::vector<Reference> references;
  std::vector<Series> series;
  LegendPlace legend = LegendPlace::top_left;
  Rgb background{255, 255, 255};
};

struct Size {
  int width_px = 760;
  int height_px = 520;
};

// Points joined by a line, no markers.
Series line_series(std::string label, std::vector<double> x, std::vector<double> y, Rgb colour,
                   Stroke stroke = Stroke::solid);
// f sampled at n evenly spaced x in [x0, x1], for fitted curves.
Series curve_series(std::string label, const std::function<double(double)>& f, double x0, double x1,
                    Rgb colour, Stroke stroke = Stroke::solid, int n = 120);

// Round tick values covering [lo, hi] with about `target` intervals, steps of 1, 2, 2.5 or 5
// times a power of ten. The first tick is <= lo and the last >= hi.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// Throws std::invalid_argument when a series' or band's columns differ in length or the plot's
// axis range is empty or not finite.
void check(const Plot& plot);

// Paints into any painter (a page of several plots, a PDF). area is in the painter's units.
void paint(const Plot& plot, QPainter& painter, const QRectF& area);
// PNG bytes, the image pixel_ratio times the logical size (2: sharp on high-density screens
// and in print at the logical size).
std::string render_png(const Plot& plot, Size size = {}, double pixel_ratio = 2.0);
// SVG text (QSvgGenerator), size in logical pixels.
std::string render_svg(const Plot& plot, Size size = {});

}  // namespace draftlab::report
