#pragma once
/// A figure as a display list: polylines, filled polygons, circles, text and clipping rectangles in
/// user units (one unit is a CSS pixel, 0.75 pt). Three back ends draw the same list: cairo's image
/// surface (PNG), cairo's PDF surface (PDF) and an SVG writer that keeps text as `<text>` elements
/// (cairo 1.16's own SVG surface turns glyphs into paths). Text is DejaVu Sans, measured by cairo
/// through fontconfig, so the layout is the same in every format. Each output carries the list's
/// digest (PNG tEXt "drawing", SVG `data-drawing`, PDF keywords) so the three can be matched.
///
/// Any input is safe: non-finite points break a line, coordinates are clamped to +-1e6 units,
/// text is made valid UTF-8 and stripped of control characters.

#include "catchsim/viz/image.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace catchsim {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
  double alpha = 1.0;  ///< 0 draws nothing
  Color with_alpha(double a) const { return {r, g, b, a}; }
};

struct Point {
  double x = 0.0, y = 0.0;
};

struct Rect {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;
};

struct Stroke {
  Color color;
  double width = 0.0;         ///< 0: no outline
  std::vector<double> dash;   ///< on/off lengths; empty: solid
};

enum class Anchor { Start, Middle, End };

struct TextStyle {
  double size = 12.0;  ///< font size in units
  bool bold = false;
  Anchor anchor = Anchor::Start;  ///< which end of the text sits at its point
  double angle = 0.0;             ///< degrees, clockwise on the page, about the text's point (-90 reads upwards)
  Color color{30, 30, 30};
};

class Drawing {
 public:
  struct Item {
    enum class Kind { Path, Circle, Text, Clip, Unclip } kind = Kind::Path;
    std::vector<Point> points;  ///< Path: vertices; Circle and Text: the one point
    bool closed = false;
    Color fill{0, 0, 0, 0.0};
    Stroke stroke;
    double radius = 0.0;
    std::string text;
    TextStyle style;
    Rect box;  ///< Clip
  };

  Drawing() = default;
  /// Non-positive or non-finite sizes become 1.
  Drawing(double width, double height);
  double width() const { return width_; }
  double height() const { return height_; }

  /// An open line; a non-finite point ends one piece and starts the next.
  void polyline(const std::vector<Point>& points, const Stroke& stroke);
  /// A closed shape, filled and/or outlined; skipped when a point is not finite.
  void polygon(const std::vector<Point>& points, Color fill, const Stroke& stroke = {});
  void rect(const Rect& r, Color fill, const Stroke& stroke = {});
  void circle(Point centre, double radius, Color fill, const Stroke& stroke = {});
  /// Text on one line whose baseline passes through `at`.
  void text(Point at, const std::string& text, const TextStyle& style);
  /// Clips what follows to `r` until the matching unclip(); clips nest by intersection.
  void clip(const Rect& r);
  void unclip();

  const std::vector<Item>& items() const { return items_; }
  /// "fnv1a64:..." of the list's canonical text: the same list, the same digest, in every format.
  std::string digest() const;

 private:
  double width_ = 1.0, height_ = 1.0;
  std::vector<Item> items_;
  int open_clips_ = 0;
  mutable std::string digest_;  ///< computed once for the three back ends; cleared by every change
};

/// Advance width of one line of text in DejaVu Sans at `size` units, as cairo lays it out.
double text_width(const std::string& text, double size, bool bold = false);
/// `text` as valid UTF-8 without control characters (each bad byte becomes '?').
std::string clean_text(const std::string& text);
/// `s` with <, >, & and " as XML (and HTML) character references.
std::string xml_escape(const std::string& s);

/// The SVG document (standalone; also valid inline in HTML5).
std::string render_svg(const Drawing& d);
/// The PDF document, page size width x height units at 0.75 pt each; fixed dates, so deterministic.
std::string render_pdf(const Drawing& d);
/// The drawing on white at `scale` pixels per unit.
Image render_image(const Drawing& d, double scale = 1.0);
/// PNG bytes of render_image, with the digest in a tEXt chunk "drawing".
std::string render_png(const Drawing& d, double scale = 2.0);

}  // namespace catchsim
