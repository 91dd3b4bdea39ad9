#pragma once
/// A small, dependency-free raster plot library: line charts, scatter plots, bar charts and
/// histograms with axes, ticks, tick labels, titles, axis labels and a legend, drawn into an
/// `Image` with a built-in 5x7 bitmap font. Output is deterministic (same inputs, same pixels).
/// Non-finite values are skipped, empty or degenerate data get a sensible default range, and every
/// drawing call clips to the image, so no input makes it crash.

#include "catchsim/viz/image.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace catchsim {

/// The default series colors, a color-blind-friendly set; any `i` (wraps, negative too).
Rgb palette(int i);

struct Series {
  std::string label;  ///< shown in the legend; empty leaves the series out of it
  std::vector<double> x, y;  ///< the shorter length is used; a non-finite x or y breaks a line
  Rgb color;  ///< no automatic coloring: pick from palette(i)
  enum class Style { Line, Points, DashedLine } style = Style::Line;
  double width = 1.5;  ///< line width in pixels; Points are discs of radius 1.5 * width
};

struct Axes {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  /// Fixed ranges; otherwise the finite data's extent, padded (y always, x for scatter plots).
  std::optional<std::pair<double, double>> x_range, y_range;
  bool legend = true;  ///< placed in the plot corner where it covers the least data
};

/// A chart of several stacked or gridded panels in one image: `columns` per row, each panel
/// `panel_width` x `panel_height`, below a common title when one is given.
Image plot_grid(const std::vector<Axes>& panels, int columns, int panel_width, int panel_height,
                const std::string& title = "");
Image plot(const Axes& axes, int width, int height);

struct Bars {
  std::string title, x_label, y_label;
  std::vector<std::string> categories;
  std::vector<double> values;            ///< one per category; a non-finite value draws no bar
  std::vector<std::string> annotations;  ///< text printed above each bar, e.g. "12/14"
  Rgb color = palette(0);
  std::optional<double> y_max;  ///< top of the value axis (the bottom is 0 unless a value is negative)
};
Image bar_chart(const Bars& bars, int width, int height);

enum class HistogramLayout {
  Overlay,     ///< each group's bars semi-transparent with a solid outline, on top of each other
  SideBySide,  ///< each bin split between the groups
};
/// Histogram of values per group (e.g. plan compute time per planner) over shared bins; with
/// `log_x` the bins are equal in log10 and non-positive values are skipped. The legend gives
/// each group's count of plotted values.
Image histogram(const std::string& title, const std::string& x_label,
                const std::vector<std::pair<std::string, std::vector<double>>>& groups, int bins,
                int width, int height, bool log_x = false,
                HistogramLayout layout = HistogramLayout::Overlay);

/// Text in the built-in font: ASCII 32..126 plus UTF-8 "°", "±" and "µ" (anything else draws as a
/// box); '\n' starts a new line. Glyphs are 5x7 with 2 rows of descenders, magnified by `scale`.
/// Horizontal text: `y` is the top of the first line; `x` is its left edge, center or right edge
/// for `align` -1, 0, 1. Vertical text is turned 90 degrees counter-clockwise (reading upwards,
/// the tops of the letters to the left): `x` is the left edge and the text starts at `y`
/// (align -1), is centered on it (0), or ends at it (1).
void draw_text(Image& img, int x, int y, const std::string& text, Rgb color, int scale = 1,
               int align = -1 /* -1 left, 0 center, 1 right */, bool vertical = false);
/// The width of the widest line of `text` in pixels.
int text_width(const std::string& text, int scale = 1);
/// The height of `text` in pixels (one line: 9 * scale, descenders included).
int text_height(const std::string& text, int scale = 1);

/// An anti-aliased line with round caps, clipped to the image; non-finite input draws nothing.
void draw_line(Image& img, double x0, double y0, double x1, double y1, Rgb color, double width = 1.0);

}  // namespace catchsim
