#include "catchsim/viz/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>

namespace catchsim {
namespace {

// ---------------------------------------------------------------------------------------------
// The built-in font, designed for this file. Each glyph is up to 5 columns wide and 9 rows tall:
// rows 0-6 hold capitals and digits (cap height 7), lowercase letters have their x-height in
// rows 2-6, and rows 7-8 hold descenders. A row is a 5-bit number whose bit 4 is the leftmost
// column; `width` is the glyph's advance before the 1-column letter gap. 'A' for example:
//   .###.  0x0E      #...#  0x11      #####  0x1F
//   #...#  0x11      #...#  0x11      ...
// Entries 0..94 are ASCII 32..126, then U+00B0 (degree), U+00B1 (plus-minus), U+00B5 (micro)
// and the box drawn for anything else.
struct Glyph {
  std::uint8_t width;
  std::uint8_t rows[9];
};

constexpr int kGlyphRows = 9;
constexpr int kLineAdvance = 11;  // glyph rows plus 2 rows of line gap

constexpr Glyph kFont[] = {
    {3, {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},  // ' '
    {1, {0x10, 0x10, 0x10, 0x10, 0x10, 0x00, 0x10, 0x00, 0x00}},  // '!'
    {3, {0x14, 0x14, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},  // '"'
    {5, {0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A, 0x00, 0x00}},  // '#'
    {5, {0x04, 0x0F, 0x14, 0x0E, 0x05, 0x1E, 0x04, 0x00, 0x00}},  // '$'
    {5, {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03, 0x00, 0x00}},  // '%'
    {5, {0x0C, 0x12, 0x14, 0x08, 0x15, 0x12, 0x0D, 0x00, 0x00}},  // '&'
    {1, {0x10, 0x10, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},  // '\''
    {3, {0x04, 0x08, 0x10, 0x10, 0x10, 0x08, 0x04, 0x00, 0x00}},  // '('
    {3, {0x10, 0x08, 0x04, 0x04, 0x04, 0x08, 0x10, 0x00, 0x00}},  // ')'
    {5, {0x00, 0x04, 0x15, 0x0E, 0x15, 0x04, 0x00, 0x00, 0x00}},  // '*'
    {5, {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00, 0x00, 0x00}},  // '+'
    {2, {0x00, 0x00, 0x00, 0x00, 0x00, 0x18, 0x18, 0x08, 0x10}},  // ','
    {4, {0x00, 0x00, 0x00, 0x1E, 0x00, 0x00, 0x00, 0x00, 0x00}},  // '-'
    {2, {0x00, 0x00, 0x00, 0x00, 0x00, 0x18, 0x18, 0x00, 0x00}},  // '.'
    {5, {0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10, 0x00, 0x00}},  // '/'
    {5, {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E, 0x00, 0x00}},  // '0'
    {5, {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E, 0x00, 0x00}},  // '1'
    {5, {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F, 0x00, 0x00}},  // '2'
    {5, {0x0E, 0x11, 0x01, 0x06, 0x01, 0x11, 0x0E, 0x00, 0x00}},  // '3'
    {5, {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02, 0x00, 0x00}},  // '4'
    {5, {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E, 0x00, 0x00}},  // '5'
    {5, {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E, 0x00, 0x00}},  // '6'
    {5, {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08, 0x00, 0x00}},  // '7'
    {5, {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E, 0x00, 0x00}},  // '8'
    {5, {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C, 0x00, 0x00}},  // '9'
    {2, {0x00, 0x18, 0x18, 0x00, 0x00, 0x18, 0x18, 0x00, 0x00}},  // ':'
    {2, {0x00, 0x18, 0x18, 0x00, 0x00, 0x18, 0x18, 0x08, 0x10}},  // ';'
    {4, {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02, 0x00, 0x00}},  // '<'
    {5, {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00, 0x00, 0x00}},  // '='
    {4, {0x10, 0x08, 0x04, 0x02, 0x04, 0x08, 0x10, 0x00, 0x00}},  // '>'
    {5, {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04, 0x00, 0x00}},  // '?'
    {5, {0x0E, 0x11, 0x17, 0x15, 0x17, 0x10, 0x0F, 0x00, 0x00}},  // '@'
    {5, {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11, 0x00, 0x00}},  // 'A'
    {5, {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E, 0x00, 0x00}},  // 'B'
    {5, {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E, 0x00, 0x00}},  // 'C'
    {5, {0x1E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1E, 0x00, 0x00}},  // 'D'
    {5, {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F, 0x00, 0x00}},  // 'E'
    {5, {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10, 0x00, 0x00}},  // 'F'
    {5, {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F, 0x00, 0x00}},  // 'G'
    {5, {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11, 0x00, 0x00}},  // 'H'
    {3, {0x1C, 0x08, 0x08, 0x08, 0x08, 0x08, 0x1C, 0x00, 0x00}},  // 'I'
    {5, {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C, 0x00, 0x00}},  // 'J'
    {5, {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11, 0x00, 0x00}},  // 'K'
    {5, {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F, 0x00, 0x00}},  // 'L'
    {5, {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11, 0x00, 0x00}},  // 'M'
    {5, {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11, 0x00, 0x00}},  // 'N'
    {5, {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E, 0x00, 0x00}},  // 'O'
    {5, {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10, 0x00, 0x00}},  // 'P'
    {5, {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D, 0x00, 0x00}},  // 'Q'
    {5, {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11, 0x00, 0x00}},  // 'R'
    {5, {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E, 0x00, 0x00}},  // 'S'
    {5, {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x00, 0x00}},  // 'T'
    {5, {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E, 0x00, 0x00}},  // 'U'
    {5, {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04, 0x00, 0x00}},  // 'V'
    {5, {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A, 0x00, 0x00}},  // 'W'
    {5, {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11, 0x00, 0x00}},  // 'X'
    {5, {0x11, 0x11, 0x0A, 0x04, 0x04, 0x04, 0x04, 0x00, 0x00}},  // 'Y'
    {5, {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F, 0x00, 0x00}},  // 'Z'
    {3, {0x1C, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1C, 0x00, 0x00}},  // '['
    {5, {0x10, 0x10, 0x08, 0x04, 0x02, 0x01, 0x01, 0x00, 0x00}},  // '\\'
    {3, {0x1C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x1C, 0x00, 0x00}},  // ']'
    {5, {0x04, 0x0A, 0x11, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},  // '^'
    {5, {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F, 0x00}},  // '_'
    {2, {0x10, 0x08, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},  // '`'
    {5, {0x00, 0x00, 0x0E, 0x01, 0x0F, 0x11, 0x0F, 0x00, 0x00}},  // 'a'
    {5, {0x10, 0x10, 0x1E, 0x11, 0x11, 0x11, 0x1E, 0x00, 0x00}},  // 'b'
    {4, {0x00, 0x00, 0x0E, 0x10, 0x10, 0x10, 0x0E, 0x00, 0x00}},  // 'c'
    {5, {0x01, 0x01, 0x0F, 0x11, 0x11, 0x11, 0x0F, 0x00, 0x00}},  // 'd'
    {5, {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E, 0x00, 0x00}},  // 'e'
    {4, {0x06, 0x08, 0x1C, 0x08, 0x08, 0x08, 0x08, 0x00, 0x00}},  // 'f'
    {5, {0x00, 0x00, 0x0F, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x0E}},  // 'g'
    {5, {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11, 0x00, 0x00}},  // 'h'
    {3, {0x08, 0x00, 0x18, 0x08, 0x08, 0x08, 0x1C, 0x00, 0x00}},  // 'i'
    {3, {0x04, 0x00, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x14, 0x08}},  // 'j'
    {4, {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12, 0x00, 0x00}},  // 'k'
    {3, {0x18, 0x08, 0x08, 0x08, 0x08, 0x08, 0x1C, 0x00, 0x00}},  // 'l'
    {5, {0x00, 0x00, 0x1A, 0x15, 0x15, 0x15, 0x15, 0x00, 0x00}},  // 'm'
    {5, {0x00, 0x00, 0x16, 0x19, 0x11, 0x11, 0x11, 0x00, 0x00}},  // 'n'
    {5, {0x00, 0x00, 0x0E, 0x11, 0x11, 0x11, 0x0E, 0x00, 0x00}},  // 'o'
    {5, {0x00, 0x00, 0x1E, 0x11, 0x11, 0x11, 0x1E, 0x10, 0x10}},  // 'p'
    {5, {0x00, 0x00, 0x0F, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x01}},  // 'q'
    {4, {0x00, 0x00, 0x16, 0x18, 0x10, 0x10, 0x10, 0x00, 0x00}},  // 'r'
    {5, {0x00, 0x00, 0x0F, 0x10, 0x0E, 0x01, 0x1E, 0x00, 0x00}},  // 's'
    {4, {0x00, 0x08, 0x1C, 0x08, 0x08, 0x08, 0x06, 0x00, 0x00}},  // 't'
    {5, {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D, 0x00, 0x00}},  // 'u'
    {5, {0x00, 0x00, 0x11, 0x11, 0x11, 0x0A, 0x04, 0x00, 0x00}},  // 'v'
    {5, {0x00, 0x00, 0x11, 0x11, 0x15, 0x15, 0x0A, 0x00, 0x00}},  // 'w'
    {5, {0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x00, 0x00}},  // 'x'
    {5, {0x00, 0x00, 0x11, 0x11, 0x11, 0x11, 0x0F, 0x01, 0x0E}},  // 'y'
    {5, {0x00, 0x00, 0x1F, 0x02, 0x04, 0x08, 0x1F, 0x00, 0x00}},  // 'z'
    {4, {0x06, 0x08, 0x08, 0x10, 0x08, 0x08, 0x06, 0x00, 0x00}},  // '{'
    {1, {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x00}},  // '|'
    {4, {0x18, 0x04, 0x04, 0x02, 0x04, 0x04, 0x18, 0x00, 0x00}},  // '}'
    {5, {0x00, 0x00, 0x08, 0x15, 0x02, 0x00, 0x00, 0x00, 0x00}},  // '~'
    {3, {0x08, 0x14, 0x08, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},  // U+00B0
    {5, {0x04, 0x04, 0x1F, 0x04, 0x04, 0x00, 0x1F, 0x00, 0x00}},  // U+00B1
    {5, {0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x1D, 0x10, 0x10}},  // U+00B5
    {5, {0x1F, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1F, 0x00, 0x00}},  // U+FFFD
};

constexpr int kDegreeGlyph = 95, kPlusMinusGlyph = 96, kMicroGlyph = 97, kBoxGlyph = 98;
static_assert(sizeof(kFont) / sizeof(kFont[0]) == 99, "95 ASCII glyphs, 3 extras and the box");

/// Decodes UTF-8 into lines of glyph indices; malformed bytes become the box.
std::vector<std::vector<int>> glyph_lines(const std::string& text) {
  std::vector<std::vector<int>> lines(1);
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const auto b = static_cast<unsigned char>(text[i]);
    std::uint32_t cp = 0xFFFD;
    std::size_t len = 1;
    auto cont = [&](std::size_t k) { return i + k < n && (static_cast<unsigned char>(text[i + k]) & 0xC0u) == 0x80u; };
    if (b < 0x80u) {
      cp = b;
    } else if ((b & 0xE0u) == 0xC0u && cont(1)) {
      cp = ((b & 0x1Fu) << 6) | (static_cast<unsigned char>(text[i + 1]) & 0x3Fu);
      len = 2;
    } else if ((b & 0xF0u) == 0xE0u && cont(1) && cont(2)) {
      len = 3;
    } else if ((b & 0xF8u) == 0xF0u && cont(1) && cont(2) && cont(3)) {
      len = 4;
    }
    i += len;
    if (cp == '\n') {
      lines.emplace_back();
    } else if (cp == '\t') {
      lines.back().push_back(0);
    } else if (cp >= 32 && cp <= 126) {
      lines.back().push_back(static_cast<int>(cp) - 32);
    } else if (cp == 0xB0) {
      lines.back().push_back(kDegreeGlyph);
    } else if (cp == 0xB1) {
      lines.back().push_back(kPlusMinusGlyph);
    } else if (cp == 0xB5) {
      lines.back().push_back(kMicroGlyph);
    } else if (cp != '\r') {
      lines.back().push_back(kBoxGlyph);
    }
  }
  return lines;
}

int line_width(const std::vector<int>& glyphs) {
  int w = 0;
  for (int g : glyphs) w += kFont[g].width + 1;
  return glyphs.empty() ? 0 : w - 1;
}

int clamp_scale(int scale) { return std::clamp(scale, 1, 64); }

// ---------------------------------------------------------------------------------------------
// Pixels.

struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< x1, y1 exclusive
  int w() const { return x1 - x0; }
  int h() const { return y1 - y0; }
};

Rect intersect(const Rect& a, const Rect& b) {
  Rect r{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
  if (r.x1 < r.x0) r.x1 = r.x0;
  if (r.y1 < r.y0) r.y1 = r.y0;
  return r;
}

Rect image_rect(const Image& img) { return {0, 0, img.width, img.height}; }

std::uint8_t mix(std::uint8_t bg, std::uint8_t fg, double a) {
  return static_cast<std::uint8_t>(std::lround(bg + (fg - bg) * a));
}

void blend(Image& img, int x, int y, Rgb c, double a) {
  if (!img.contains(x, y) || !(a > 0.0)) return;
  if (a >= 1.0) {
    img.set(x, y, c);
    return;
  }
  const Rgb bg = img.at(x, y);
  img.set(x, y, {mix(bg.r, c.r, a), mix(bg.g, c.g, a), mix(bg.b, c.b, a)});
}

/// Fills [x0, x1) x [y0, y1) within `clip` (and the image).
void fill_rect(Image& img, int x0, int y0, int x1, int y1, Rgb c, double alpha = 1.0, const Rect* clip = nullptr) {
  Rect r = intersect({x0, y0, x1, y1}, image_rect(img));
  if (clip != nullptr) r = intersect(r, *clip);
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) blend(img, x, y, c, alpha);
}

/// Clips the segment to [xmin, xmax] x [ymin, ymax] (Liang-Barsky); false when nothing is left.
/// A clipped end is put exactly on the boundary it was cut at, so that even a segment between
/// far-off points (where t * d loses all precision) crosses the box where it should.
bool clip_segment(double& ax, double& ay, double& bx, double& by, double xmin, double ymin, double xmax,
                  double ymax) {
  const double dx = bx - ax, dy = by - ay;
  if (!std::isfinite(dx) || !std::isfinite(dy)) return false;
  double t0 = 0.0, t1 = 1.0;
  int e0 = -1, e1 = -1;  // the edge that cut each end: 0 xmin, 1 xmax, 2 ymin, 3 ymax
  auto edge = [&](double p, double q, int which) {
    if (p == 0.0) return q >= 0.0;
    const double r = q / p;
    if (p < 0.0) {
      if (r > t1) return false;
      if (r > t0) {
        t0 = r;
        e0 = which;
      }
    } else {
      if (r < t0) return false;
      if (r < t1) {
        t1 = r;
        e1 = which;
      }
    }
    return true;
  };
  if (!edge(-dx, ax - xmin, 0) || !edge(dx, xmax - ax, 1) || !edge(-dy, ay - ymin, 2) || !edge(dy, ymax - ay, 3))
    return false;
  const double bounds[4] = {xmin, xmax, ymin, ymax};
  auto at = [&](double t, int which, double& x, double& y) {
    x = std::clamp(ax + t * dx, xmin, xmax);
    y = std::clamp(ay + t * dy, ymin, ymax);
    if (which == 0 || which == 1) x = bounds[which];
    if (which == 2 || which == 3) y = bounds[which];
  };
  double nax = ax, nay = ay, nbx = bx, nby = by;
  if (e0 >= 0) at(t0, e0, nax, nay);
  if (e1 >= 0) at(t1, e1, nbx, nby);
  // Rounding can let through a segment that only passes near the box (t0 == t1 == 1 for an end
  // outside it): what is left must lie in the box.
  auto inside = [&](double x, double y) { return x >= xmin && x <= xmax && y >= ymin && y <= ymax; };
  if (!inside(nax, nay) || !inside(nbx, nby)) return false;
  ax = nax;
  ay = nay;
  bx = nbx;
  by = nby;
  return true;
}

bool finite(double a, double b) { return std::isfinite(a) && std::isfinite(b); }

/// Anti-aliased coverage of one color over a rectangle: shapes are combined by taking the
/// maximum, so overlapping segments of a polyline do not darken their joints.
class Mask {
 public:
  explicit Mask(const Rect& r) : r_(r), c_(static_cast<std::size_t>(std::max(0, r.w())) * std::max(0, r.h()), 0.0f) {
    dirty_ = {r.x1, r.y1, r.x0, r.y0};
  }
  const Rect& rect() const { return r_; }
  float at(int x, int y) const { return c_[index(x, y)]; }

  /// A segment with round caps of half-width `hw`, coordinates in pixels (pixel centers at +0.5).
  void segment(double ax, double ay, double bx, double by, double hw) {
    if (!finite(ax, ay) || !finite(bx, by) || !(hw > 0.0) || r_.w() <= 0 || r_.h() <= 0) return;
    const double m = hw + 1.0;
    if (!clip_segment(ax, ay, bx, by, r_.x0 - m, r_.y0 - m, r_.x1 + m, r_.y1 + m)) return;
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    if (len2 < 1e-12) {
      disc(ax, ay, hw);
      return;
    }
    const int px0 = std::max(r_.x0, static_cast<int>(std::floor(std::min(ax, bx) - m)));
    const int px1 = std::min(r_.x1 - 1, static_cast<int>(std::ceil(std::max(ax, bx) + m)));
    const int py0 = std::max(r_.y0, static_cast<int>(std::floor(std::min(ay, by) - m)));
    const int py1 = std::min(r_.y1 - 1, static_cast<int>(std::ceil(std::max(ay, by) + m)));
    const double len = std::sqrt(len2), reach2 = (hw + 0.5) * (hw + 0.5);
    auto cover = [&](int px, int py) {
      const double qx = px + 0.5 - ax, qy = py + 0.5 - ay;
      const double t = std::clamp((qx * dx + qy * dy) / len2, 0.0, 1.0);
      const double ex = qx - t * dx, ey = qy - t * dy, d2 = ex * ex + ey * ey;
      if (d2 < reach2) put(px, py, hw + 0.5 - std::sqrt(d2));
    };
    if (std::fabs(dy) > std::fabs(dx)) {
      const double e = (hw + 1.5) * len / std::fabs(dy) + m;
      for (int py = py0; py <= py1; ++py) {
        const double cx = ax + (py + 0.5 - ay) * dx / dy;
        const int xs = std::max(px0, static_cast<int>(std::floor(cx - e)));
        const int xe = std::min(px1, static_cast<int>(std::ceil(cx + e)));
        for (int px = xs; px <= xe; ++px) cover(px, py);
      }
    } else {
      const double e = (hw + 1.5) * len / std::fabs(dx) + m;
      for (int px = px0; px <= px1; ++px) {
        const double cy = ay + (px + 0.5 - ax) * dy / dx;
        const int ys = std::max(py0, static_cast<int>(std::floor(cy - e)));
        const int ye = std::min(py1, static_cast<int>(std::ceil(cy + e)));
        for (int py = ys; py <= ye; ++py) cover(px, py);
      }
    }
  }

  void disc(double cx, double cy, double radius) {
    if (!finite(cx, cy) || !(radius > 0.0)) return;
    const double m = radius + 1.0;
    if (cx < r_.x0 - m || cy < r_.y0 - m || cx > r_.x1 + m || cy > r_.y1 + m) return;
    const int px0 = std::max(r_.x0, static_cast<int>(std::floor(cx - m)));
    const int px1 = std::min(r_.x1 - 1, static_cast<int>(std::ceil(cx + m)));
    const int py0 = std::max(r_.y0, static_cast<int>(std::floor(cy - m)));
    const int py1 = std::min(r_.y1 - 1, static_cast<int>(std::ceil(cy + m)));
    const double reach2 = (radius + 0.5) * (radius + 0.5);
    for (int py = py0; py <= py1; ++py)
      for (int px = px0; px <= px1; ++px) {
        const double ex = px + 0.5 - cx, ey = py + 0.5 - cy, d2 = ex * ex + ey * ey;
        if (d2 < reach2) put(px, py, radius + 0.5 - std::sqrt(d2));
      }
  }

  void composite(Image& img, Rgb color, double alpha = 1.0) const {
    for (int y = dirty_.y0; y < dirty_.y1; ++y)
      for (int x = dirty_.x0; x < dirty_.x1; ++x) {
        const float c = c_[index(x, y)];
        if (c > 0.0f) blend(img, x, y, color, c * alpha);
      }
  }

 private:
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y - r_.y0) * static_cast<std::size_t>(r_.w()) + static_cast<std::size_t>(x - r_.x0);
  }
  void put(int x, int y, double coverage) {
    if (!(coverage > 0.0)) return;
    float& c = c_[index(x, y)];
    c = std::max(c, static_cast<float>(std::min(coverage, 1.0)));
    dirty_.x0 = std::min(dirty_.x0, x);
    dirty_.y0 = std::min(dirty_.y0, y);
    dirty_.x1 = std::max(dirty_.x1, x + 1);
    dirty_.y1 = std::max(dirty_.y1, y + 1);
  }

  Rect r_;
  std::vector<float> c_;
  Rect dirty_;
};

struct Point {
  double x, y;
};

/// Dashes along a polyline, the pattern continuing across its vertices.
class Dasher {
 public:
  Dasher(Mask& mask, double hw, double on, double off) : mask_(mask), hw_(hw), on_(on), period_(on + off) {}
  void reset() { phase_ = 0.0; }
  void segment(double ax, double ay, double bx, double by) {
    const double full = std::hypot(bx - ax, by - ay);
    if (!std::isfinite(full) || full <= 0.0) return;
    double cax = ax, cay = ay, cbx = bx, cby = by;
    const Rect& r = mask_.rect();
    const double m = hw_ + 1.0;
    if (!clip_segment(cax, cay, cbx, cby, r.x0 - m, r.y0 - m, r.x1 + m, r.y1 + m)) {
      advance(full);
      return;
    }
    const double before = std::hypot(cax - ax, cay - ay), len = std::hypot(cbx - cax, cby - cay);
    advance(before);
    const double ux = (bx - ax) / full, uy = (by - ay) / full;
    double pos = 0.0;
    while (pos < len) {
      const bool on = phase_ < on_;
      const double step = std::min(len - pos, (on ? on_ : period_) - phase_);
      if (on) mask_.segment(cax + ux * pos, cay + uy * pos, cax + ux * (pos + step), cay + uy * (pos + step), hw_);
      pos += step;
      phase_ += step;
      if (phase_ >= period_ - 1e-9) phase_ = 0.0;
    }
    advance(std::max(0.0, full - before - len));
  }

 private:
  void advance(double d) { phase_ = std::fmod(phase_ + d, period_); }
  Mask& mask_;
  double hw_, on_, period_;
  double phase_ = 0.0;
};

// ---------------------------------------------------------------------------------------------
// Text helpers.

/// Cuts `text` (at a UTF-8 character boundary) and appends ".." until it fits in `max_w`.
std::string fit_text(const std::string& text, int max_w, int scale) {
  if (text_width(text, scale) <= max_w) return text;
  std::string t = text;
  while (!t.empty()) {
    t.pop_back();
    while (!t.empty() && (static_cast<unsigned char>(t.back()) & 0xC0u) == 0x80u) t.pop_back();
    if (!t.empty() && (static_cast<unsigned char>(t.back()) & 0xC0u) == 0xC0u) t.pop_back();
    if (text_width(t + "..", scale) <= max_w) return t + "..";
  }
  return "";
}

// ---------------------------------------------------------------------------------------------
// Ticks.

struct Tick {
  double value;  ///< in axis units (log10 of the value on a log axis)
  std::string label;
};

struct Axis {
  double lo = 0.0, hi = 1.0;  ///< in axis units
  bool log = false;
  std::vector<Tick> major;
  std::vector<double> minor;
  double to_axis(double v) const { return log ? (v > 0.0 ? std::log10(v) : std::nan("")) : v; }
};

/// The smallest 1-2-5 step >= raw.
double nice_step(double raw) {
  if (!(raw > 0.0) || !std::isfinite(raw)) return 1.0;
  const double base = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * base >= raw * (1.0 - 1e-9)) return m * base;
  return 10.0 * base;
}

/// The 1-2-5 step nearest to raw (on a log scale).
double nearest_nice_step(double raw) {
  if (!(raw > 0.0) || !std::isfinite(raw)) return 1.0;
  const double base = std::pow(10.0, std::floor(std::log10(raw)));
  double best = base, best_err = std::numeric_limits<double>::infinity();
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    const double err = std::fabs(std::log(m * base / raw));
    if (err < best_err) {
      best_err = err;
      best = m * base;
    }
  }
  return best;
}

double next_step(double step) {
  const double base = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  const double m = step / base;
  return (m < 1.5 ? 2.0 : m < 3.5 ? 5.0 : 10.0) * base;
}

/// "1e+06" -> "1e6", "2.5e-05" -> "2.5e-5".
std::string compact_exponent(std::string s) {
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mant = s.substr(0, e), ex = s.substr(e + 1);
  bool neg = false;
  if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) {
    neg = ex[0] == '-';
    ex.erase(0, 1);
  }
  while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
  return mant + "e" + (neg ? "-" : "") + ex;
}

std::string format_tick(double v, double step, double maxabs) {
  if (std::fabs(v) < step * 1e-6) v = 0.0;
  char buf[64];
  if (maxabs >= 1e6 || step < 1e-4) {
    const double mag = std::floor(std::log10(std::max(maxabs, step))) - std::floor(std::log10(step));
    const int decimals = static_cast<int>(std::clamp(mag, 0.0, 14.0));
    if (v == 0.0) return "0";
    std::snprintf(buf, sizeof buf, "%.*e", decimals, v);
    return compact_exponent(buf);
  }
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 12);
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// Linear ticks over [lo, hi] spread over `pixels`, labels at least `room(label)` pixels apart.
Axis linear_axis(double lo, double hi, int pixels, double target_px, bool integers,
                 const std::function<int(const std::string&)>& room) {
  Axis a;
  a.lo = lo;
  a.hi = hi;
  const double span = hi - lo;
  const double maxabs = std::max(std::fabs(lo), std::fabs(hi));
  double step = nearest_nice_step(span / std::max(3.0, pixels / target_px));
  if (integers) step = std::max(step, 1.0);
  for (int attempt = 0; attempt < 60; ++attempt, step = next_step(step)) {
    if (span / step > 200.0) continue;
    const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
    a.major.clear();
    for (double i = first; i <= last; i += 1.0) {
      const double v = i * step;
      a.major.push_back({v, format_tick(v, step, maxabs)});
    }
    int need = 0;
    for (const Tick& t : a.major) need = std::max(need, room(t.label));
    if (step / span * pixels >= need || attempt == 59) break;
  }
  return a;
}

std::string format_log_value(double v) {
  char buf[64];
  const double e = std::floor(std::log10(v) + 1e-9);
  if (e >= -3 && e <= 5) {
    std::snprintf(buf, sizeof buf, "%.*f", static_cast<int>(std::max(0.0, -e)), v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return compact_exponent(buf);
}

/// Log10 ticks over [lo, hi] (in decades): every k-th decade labelled, 2..9 as minor ticks;
/// under a decade, 1-2-5 or linear ticks instead.
Axis log_axis(double lo, double hi, int pixels, const std::function<int(const std::string&)>& room) {
  Axis a;
  a.lo = lo;
  a.hi = hi;
  a.log = true;
  const double span = hi - lo, px_per_decade = pixels / span;
  const double d0 = std::ceil(lo - 1e-9), d1 = std::floor(hi + 1e-9);
  if (d1 - d0 >= 1.0) {
    int need = 0;
    for (double d = d0; d <= d1; d += 1.0) need = std::max(need, room(format_log_value(std::pow(10.0, d))));
    int every = 1;
    while (every * px_per_decade < need && every < 1000) every = every < 2 ? 2 : every < 5 ? 5 : every * 2;
    // With room for them, 2 and 5 times each decade are labelled too.
    bool dense = every == 1;
    for (double d = std::floor(lo); dense && d <= hi; d += 1.0)
      for (double m : {2.0, 5.0})
        dense = dense && std::log10(2.0) * px_per_decade >= room(format_log_value(m * std::pow(10.0, d)));
    for (double d = std::floor(lo); d <= hi; d += 1.0) {
      if (d >= d0 - 1e-9 && static_cast<long long>(std::llround(d - d0)) % every == 0)
        a.major.push_back({d, format_log_value(std::pow(10.0, d))});
      if (dense)
        for (double m : {2.0, 5.0}) {
          const double v = d + std::log10(m);
          if (v >= lo - 1e-9 && v <= hi + 1e-9) a.major.push_back({v, format_log_value(m * std::pow(10.0, d))});
        }
    }
    if (every == 1 && px_per_decade >= 20.0)
      for (double d = std::floor(lo); d <= hi; d += 1.0)
        for (int m = 2; m <= 9; ++m) {
          const double v = d + std::log10(m);
          if (v >= lo && v <= hi) a.minor.push_back(v);
        }
    return a;
  }
  // Less than two decades boundaries in view: 1-2-5 values, else linear ticks in value space.
  std::vector<Tick> ticks;
  for (double d = std::floor(lo); d <= hi; d += 1.0)
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = d + std::log10(m);
      if (v >= lo - 1e-9 && v <= hi + 1e-9) ticks.push_back({v, format_log_value(std::pow(10.0, v))});
    }
  bool fits = ticks.size() >= 2;
  for (std::size_t i = 1; fits && i < ticks.size(); ++i)
    fits = (ticks[i].value - ticks[i - 1].value) * px_per_decade >= room(ticks[i].label);
  if (fits) {
    a.major = ticks;
    return a;
  }
  const double vlo = std::pow(10.0, lo), vhi = std::pow(10.0, hi);
  if (!(vlo > 0.0) || !std::isfinite(vhi) || !(vhi > vlo)) return a;
  // Linear ticks in value space are unevenly spaced on the log axis (densest at the low end):
  // space them as if the whole axis were as dense as that end.
  const double as_linear = pixels * (std::pow(10.0, span) - 1.0) / (span * std::log(10.0));
  Axis lin = linear_axis(vlo, vhi, static_cast<int>(std::clamp(as_linear, 1.0, 1e6)), 60.0, false, room);
  for (const Tick& t : lin.major)
    if (t.value > 0.0) a.major.push_back({std::log10(t.value), t.label});
  return a;
}

/// [lo, hi] made usable: finite, ordered, not empty.
std::pair<double, double> usable_range(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
  if (lo > hi) std::swap(lo, hi);
  lo = std::max(lo, -1e300);
  hi = std::min(hi, 1e300);
  // All equal (to within rounding, or a span too small to label): +-10% around the value, or
  // +-1 around one that is (nearly) zero.
  if (hi - lo <= 1e-12 * std::max(std::fabs(lo), std::fabs(hi)) || hi - lo < 1e-200) {
    const double c = 0.5 * lo + 0.5 * hi, h = std::fabs(c) * 0.1;
    return h < 1e-200 ? std::pair{c - 1.0, c + 1.0} : std::pair{c - h, c + h};
  }
  return {lo, hi};
}

std::pair<double, double> padded(double lo, double hi, double frac) {
  const auto r = usable_range(lo, hi);
  const double p = (r.second - r.first) * frac;
  return usable_range(r.first - p, r.second + p);
}

// ---------------------------------------------------------------------------------------------
// Panels: a frame with title, axis labels, ticks and a legend.

const Rgb kText{35, 35, 35}, kTickText{70, 70, 70}, kFrame{90, 90, 90}, kGrid{228, 228, 228};

int base_scale(int w, int h) { return std::clamp(std::min(w / 600, h / 450), 1, 8); }

struct Panel {
  Rect outer;
  int s = 1;    ///< font scale for labels and ticks
  int ts = 1;   ///< font scale of the title
  int L = 0, T = 0, R = 0, B = 0;  ///< the plot frame's pixel columns and rows (inclusive)
  std::string title, x_label, y_label;

  int pad() const { return 6 * s; }
  int gap() const { return 4 * s; }
  int tick() const { return 4 * s; }
  int glyph_h() const { return kGlyphRows * s; }
  Rect plot_rect() const { return {L, T, R + 1, B + 1}; }
  double px(const Axis& a, double v) const { return L + 0.5 + (v - a.lo) / (a.hi - a.lo) * (R - L); }
  double py(const Axis& a, double v) const { return B + 0.5 - (v - a.lo) / (a.hi - a.lo) * (B - T); }
};

/// Lays out `p` inside p.outer: vertical margins first, then the y axis from the plot height
/// (its labels set the left margin), then the x axis from the plot width.
void layout(Panel& p, bool x_tick_labels, const std::function<Axis(int)>& make_y, Axis& y,
            const std::function<Axis(int)>& make_x, Axis& x, int right_min) {
  const Rect& o = p.outer;
  p.s = base_scale(o.w(), o.h());
  const int s = p.s;
  int title_h = 0;
  if (!p.title.empty()) {
    p.ts = (o.w() >= 400 && o.h() >= 300) ? 2 * s : s;
    if (text_width(p.title, p.ts) > o.w() - 2 * p.pad()) p.ts = s;
    p.title = fit_text(p.title, o.w() - 2 * p.pad(), p.ts);
    title_h = text_height(p.title, p.ts) + p.gap();
  }
  p.T = o.y0 + p.pad() + title_h + (title_h > 0 ? 0 : 4 * s);
  const int bottom = p.tick() + (x_tick_labels ? s + p.glyph_h() : 0) + (p.x_label.empty() ? 0 : p.gap() + p.glyph_h()) + p.pad();
  p.T = std::clamp(p.T, o.y0, std::max(o.y0, o.y1 - 2));
  p.B = std::clamp(o.y1 - 1 - bottom, p.T + 1, std::max(p.T + 1, o.y1 - 1));
  y = make_y(p.B - p.T);
  int y_w = 0;
  for (const Tick& t : y.major) y_w = std::max(y_w, text_width(t.label, s));
  const int left = p.pad() + (p.y_label.empty() ? 0 : p.glyph_h() + p.gap()) + y_w + 2 * s + p.tick();
  p.L = std::clamp(o.x0 + left, o.x0, std::max(o.x0, o.x1 - 2));
  p.R = std::clamp(o.x1 - 1 - std::max(p.pad(), right_min), p.L + 1, std::max(p.L + 1, o.x1 - 1));
  x = make_x(p.R - p.L);
}

void draw_title_and_labels(Image& img, const Panel& p) {
  const Rect& o = p.outer;
  if (!p.title.empty()) {
    const int w = text_width(p.title, p.ts);
    const int cx = std::clamp((p.L + p.R) / 2, o.x0 + p.pad() + w / 2, std::max(o.x0 + p.pad() + w / 2, o.x1 - p.pad() - w / 2));
    draw_text(img, cx, o.y0 + p.pad(), p.title, kText, p.ts, 0);
  }
  if (!p.x_label.empty()) {
    const std::string t = fit_text(p.x_label, o.w() - 2 * p.pad(), p.s);
    const int w = text_width(t, p.s);
    const int cx = std::clamp((p.L + p.R) / 2, o.x0 + p.pad() + w / 2, std::max(o.x0 + p.pad() + w / 2, o.x1 - p.pad() - w / 2));
    draw_text(img, cx, o.y1 - p.pad() - p.glyph_h(), t, kText, p.s, 0);
  }
  if (!p.y_label.empty()) {
    const std::string t = fit_text(p.y_label, o.h() - 2 * p.pad(), p.s);
    const int w = text_width(t, p.s);
    const int cy = std::clamp((p.T + p.B) / 2, o.y0 + p.pad() + w / 2, std::max(o.y0 + p.pad() + w / 2, o.y1 - p.pad() - w / 2));
    draw_text(img, o.x0 + p.pad(), cy, t, kText, p.s, 0, true);
  }
}

void draw_grid(Image& img, const Panel& p, const Axis* x, const Axis& y) {
  const Rect pr = p.plot_rect();
  if (x != nullptr)
    for (const Tick& t : x->major) {
      const int c = static_cast<int>(std::floor(p.px(*x, t.value)));
      fill_rect(img, c, p.T, c + 1, p.B + 1, kGrid, 1.0, &pr);
    }
  for (const Tick& t : y.major) {
    const int r = static_cast<int>(std::floor(p.py(y, t.value)));
    fill_rect(img, p.L, r, p.R + 1, r + 1, kGrid, 1.0, &pr);
  }
}

/// The frame, ticks and tick labels; x ticks only when `x` is given.
void draw_axes(Image& img, const Panel& p, const Axis* x, const Axis& y) {
  const int s = p.s;
  fill_rect(img, p.L, p.T, p.R + 1, p.T + 1, kFrame);
  fill_rect(img, p.L, p.B, p.R + 1, p.B + 1, kFrame);
  fill_rect(img, p.L, p.T, p.L + 1, p.B + 1, kFrame);
  fill_rect(img, p.R, p.T, p.R + 1, p.B + 1, kFrame);
  for (const Tick& t : y.major) {
    const int r = static_cast<int>(std::floor(p.py(y, t.value)));
    if (r >= p.T - 1 && r <= p.B + 1) fill_rect(img, p.L - p.tick(), r, p.L, r + 1, kFrame);
  }
  // y labels bottom-up, skipping any that would touch the one below.
  int prev_top = std::numeric_limits<int>::max();
  for (const Tick& t : y.major) {
    const int r = static_cast<int>(std::floor(p.py(y, t.value)));
    if (r < p.T - 1 || r > p.B + 1) continue;
    const int top = std::clamp(r - (7 * s) / 2, p.outer.y0, std::max(p.outer.y0, p.outer.y1 - 7 * s));
    if (top + 7 * s + 2 * s > prev_top) continue;
    draw_text(img, p.L - p.tick() - 2 * s, top, t.label, kTickText, s, 1);
    prev_top = top;
  }
  for (double v : y.minor) {
    const int r = static_cast<int>(std::floor(p.py(y, v)));
    fill_rect(img, p.L - p.tick() / 2, r, p.L, r + 1, kFrame);
  }
  if (x == nullptr) return;
  int prev_end = std::numeric_limits<int>::min();
  for (const Tick& t : x->major) {
    const int c = static_cast<int>(std::floor(p.px(*x, t.value)));
    if (c < p.L - 1 || c > p.R + 1) continue;
    fill_rect(img, c, p.B + 1, c + 1, p.B + 1 + p.tick(), kFrame);
    const int w = text_width(t.label, s);
    const int left = std::clamp(c - w / 2, p.outer.x0, std::max(p.outer.x0, p.outer.x1 - w));
    if (left <= prev_end + 3 * s) continue;
    draw_text(img, left, p.B + 1 + p.tick() + s, t.label, kTickText, s, -1);
    prev_end = left + w;
  }
  for (double v : x->minor) {
    const int c = static_cast<int>(std::floor(p.px(*x, v)));
    fill_rect(img, c, p.B + 1, c + 1, p.B + 1 + p.tick() / 2, kFrame);
  }
}

struct LegendEntry {
  std::string label;
  Rgb color;
  enum class Kind { Line, Dashed, Points, Box, SolidBox } kind = Kind::Line;
  double width = 1.5;
};

/// Draws the legend in the plot corner whose box covers the fewest occupied pixels.
void draw_legend(Image& img, const Panel& p, const std::vector<LegendEntry>& entries,
                 const std::vector<std::uint8_t>& occupied) {
  if (entries.empty()) return;
  const int s = p.s;
  const int pw = p.R - p.L + 1;
  const int ip = 4 * s, row = 12 * s, sample = 22 * s, tg = 5 * s, inset = 5 * s;
  const int max_label = std::max(30 * s, pw - 2 * inset - 2 * ip - sample - tg);
  std::vector<std::string> labels;
  int lw = 0;
  for (const LegendEntry& e : entries) {
    labels.push_back(fit_text(e.label, max_label, s));
    lw = std::max(lw, text_width(labels.back(), s));
  }
  const int bw = 2 * ip + sample + tg + lw;
  const int bh = 2 * ip + static_cast<int>(entries.size()) * row - 3 * s;
  const int xs[4] = {p.R - inset - bw + 1, p.L + inset, p.R - inset - bw + 1, p.L + inset};
  const int ys[4] = {p.T + inset, p.T + inset, p.B - inset - bh + 1, p.B - inset - bh + 1};
  int best = 0;
  long long best_cost = std::numeric_limits<long long>::max();
  for (int k = 0; k < 4; ++k) {
    long long cost = 0;
    for (int y = std::max(ys[k], p.T); y < std::min(ys[k] + bh, p.B + 1); ++y)
      for (int x = std::max(xs[k], p.L); x < std::min(xs[k] + bw, p.R + 1); ++x)
        cost += occupied[static_cast<std::size_t>(y - p.T) * static_cast<std::size_t>(pw) + static_cast<std::size_t>(x - p.L)];
    if (cost < best_cost) {
      best_cost = cost;
      best = k;
    }
  }
  const Rect pr = p.plot_rect();
  const int x0 = xs[best], y0 = ys[best];
  fill_rect(img, x0, y0, x0 + bw, y0 + bh, {255, 255, 255}, 0.9, &pr);
  const Rgb border{175, 175, 175};
  fill_rect(img, x0, y0, x0 + bw, y0 + 1, border, 1.0, &pr);
  fill_rect(img, x0, y0 + bh - 1, x0 + bw, y0 + bh, border, 1.0, &pr);
  fill_rect(img, x0, y0, x0 + 1, y0 + bh, border, 1.0, &pr);
  fill_rect(img, x0 + bw - 1, y0, x0 + bw, y0 + bh, border, 1.0, &pr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const int ty = y0 + ip + static_cast<int>(i) * row;
    const double cy = ty + (7 * s) / 2 + 0.5;
    const int sx0 = x0 + ip, sx1 = sx0 + sample;
    Mask m(intersect(pr, {sx0 - 4 * s, ty - 2 * s, sx1 + 4 * s, ty + row}));
    const double hw = std::max(0.5, 0.5 * e.width * s);
    switch (e.kind) {
      case LegendEntry::Kind::Line: m.segment(sx0 + 0.5, cy, sx1 - 0.5, cy, hw); break;
      case LegendEntry::Kind::Dashed: {
        Dasher d(m, hw, 6.0 * s, 2.0 * s);
        d.segment(sx0 + 0.5, cy, sx1 - 0.5, cy);
        break;
      }
      case LegendEntry::Kind::Points: m.disc(0.5 * (sx0 + sx1), cy, std::max(1.5, 1.5 * e.width) * s); break;
      case LegendEntry::Kind::Box:
      case LegendEntry::Kind::SolidBox: break;
    }
    if (e.kind == LegendEntry::Kind::SolidBox) fill_rect(img, sx0 + 4 * s, ty, sx1 - 4 * s, ty + 7 * s, e.color, 1.0, &pr);
    if (e.kind == LegendEntry::Kind::Box) {
      fill_rect(img, sx0 + 4 * s, ty, sx1 - 4 * s, ty + 7 * s, e.color, 0.45, &pr);
      fill_rect(img, sx0 + 4 * s, ty, sx1 - 4 * s, ty + s, e.color, 1.0, &pr);
      fill_rect(img, sx0 + 4 * s, ty + 6 * s, sx1 - 4 * s, ty + 7 * s, e.color, 1.0, &pr);
      fill_rect(img, sx0 + 4 * s, ty, sx0 + 5 * s, ty + 7 * s, e.color, 1.0, &pr);
      fill_rect(img, sx1 - 5 * s, ty, sx1 - 4 * s, ty + 7 * s, e.color, 1.0, &pr);
    }
    m.composite(img, e.color);
    draw_text(img, sx1 + tg, ty, labels[i], kText, s, -1);
  }
}

/// Marks the pixels of `m` with some coverage in the plot's occupancy grid.
void mark(std::vector<std::uint8_t>& occupied, const Panel& p, const Mask& m) {
  const Rect& r = m.rect();
  const int pw = p.R - p.L + 1;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      if (m.at(x, y) > 0.25f) occupied[static_cast<std::size_t>(y - p.T) * static_cast<std::size_t>(pw) + static_cast<std::size_t>(x - p.L)] = 1;
}

std::function<int(const std::string&)> width_room(int s) {
  return [s](const std::string& label) { return text_width(label, s) + 8 * s; };
}
std::function<int(const std::string&)> height_room(int s) {
  return [s](const std::string&) { return 7 * s + 6 * s; };
}

/// One Axes drawn into `outer` of `img`.
void render_axes(Image& img, const Rect& outer, const Axes& axes) {
  // The finite data's extent.
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  bool points = false;
  for (const Series& sr : axes.series) {
    const std::size_t n = std::min(sr.x.size(), sr.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!finite(sr.x[i], sr.y[i])) continue;
      xlo = std::min(xlo, sr.x[i]);
      xhi = std::max(xhi, sr.x[i]);
      ylo = std::min(ylo, sr.y[i]);
      yhi = std::max(yhi, sr.y[i]);
    }
    points = points || sr.style == Series::Style::Points;
  }
  std::pair<double, double> xr = axes.x_range ? usable_range(axes.x_range->first, axes.x_range->second)
                                              : padded(xlo, xhi, points ? 0.04 : 0.0);
  std::pair<double, double> yr = axes.y_range ? usable_range(axes.y_range->first, axes.y_range->second)
                                              : padded(ylo, yhi, 0.06);

  Panel p;
  p.outer = outer;
  p.title = axes.title;
  p.x_label = axes.x_label;
  p.y_label = axes.y_label;
  Axis x, y;
  const int s = base_scale(outer.w(), outer.h());
  const int right = std::max(text_width(format_tick(xr.second, nice_step((xr.second - xr.first) / 5), std::fabs(xr.second)), s) / 2 + 2 * s, 6 * s);
  layout(
      p, true, [&](int px) { return linear_axis(yr.first, yr.second, px, 45.0 * s, false, height_room(s)); }, y,
      [&](int px) { return linear_axis(xr.first, xr.second, px, 80.0 * s, false, width_room(s)); }, x, right);
  draw_grid(img, p, &x, y);

  const Rect pr = p.plot_rect();
  std::vector<std::uint8_t> occupied(static_cast<std::size_t>(pr.w()) * static_cast<std::size_t>(pr.h()), 0);
  std::vector<LegendEntry> legend;
  for (const Series& sr : axes.series) {
    const std::size_t n = std::min(sr.x.size(), sr.y.size());
    const double width = std::isfinite(sr.width) ? std::clamp(sr.width, 0.5, 50.0) : 1.5;
    const double hw = 0.5 * width * s;
    Mask m(pr);
    Dasher dash(m, hw, (5.0 + 2.0 * width) * s, (2.0 + 1.5 * width) * s);
    bool have_prev = false;
    Point prev{0, 0};
    for (std::size_t i = 0; i < n; ++i) {
      const double X = p.px(x, sr.x[i]), Y = p.py(y, sr.y[i]);
      if (!finite(sr.x[i], sr.y[i]) || !finite(X, Y)) {
        have_prev = false;
        dash.reset();
        continue;
      }
      switch (sr.style) {
        case Series::Style::Points: m.disc(X, Y, 1.5 * width * s); break;
        case Series::Style::Line:
          if (have_prev) m.segment(prev.x, prev.y, X, Y, hw);
          else if (i + 1 >= n || !finite(sr.x[i + 1], sr.y[i + 1])) m.disc(X, Y, std::max(hw, 1.0));
          break;
        case Series::Style::DashedLine:
          if (have_prev) dash.segment(prev.x, prev.y, X, Y);
          else if (i + 1 >= n || !finite(sr.x[i + 1], sr.y[i + 1])) m.disc(X, Y, std::max(hw, 1.0));
          break;
      }
      prev = {X, Y};
      have_prev = true;
    }
    m.composite(img, sr.color);
    mark(occupied, p, m);
    if (!sr.label.empty()) {
      const auto kind = sr.style == Series::Style::Points       ? LegendEntry::Kind::Points
                        : sr.style == Series::Style::DashedLine ? LegendEntry::Kind::Dashed
                                                                : LegendEntry::Kind::Line;
      legend.push_back({sr.label, sr.color, kind, width});
    }
  }
  draw_axes(img, p, &x, y);
  if (axes.legend) draw_legend(img, p, legend, occupied);
  draw_title_and_labels(img, p);
}

int clamp_size(int v) { return std::clamp(v, 1, 1 << 14); }

}  // namespace

// ---------------------------------------------------------------------------------------------

Rgb palette(int i) {
  static const Rgb colors[] = {{0, 114, 178},  {213, 94, 0},   {0, 158, 115}, {204, 121, 167},
                               {230, 159, 0},  {86, 180, 233}, {90, 90, 90},  {140, 86, 75}};
  constexpr int n = static_cast<int>(sizeof(colors) / sizeof(colors[0]));
  return colors[((i % n) + n) % n];
}

int text_width(const std::string& text, int scale) {
  int w = 0;
  for (const auto& line : glyph_lines(text)) w = std::max(w, line_width(line));
  return w * clamp_scale(scale);
}

int text_height(const std::string& text, int scale) {
  const int lines = static_cast<int>(glyph_lines(text).size());
  return ((lines - 1) * kLineAdvance + kGlyphRows) * clamp_scale(scale);
}

void draw_text(Image& img, int x, int y, const std::string& text, Rgb color, int scale, int align, bool vertical) {
  const long long s = clamp_scale(scale);
  const auto lines = glyph_lines(text);
  // Positions in long long: the text may start far outside the image.
  auto clipped = [&](long long v, int hi) { return static_cast<int>(std::clamp(v, 0LL, static_cast<long long>(hi))); };
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const long long w = line_width(lines[li]) * s;
    long long u = align < 0 ? 0 : align == 0 ? -(w / 2) : -w;  // along the text
    const long long v0 = static_cast<long long>(li) * kLineAdvance * s;  // across it, downwards from the top
    for (int g : lines[li]) {
      const Glyph& glyph = kFont[g];
      for (int row = 0; row < kGlyphRows; ++row)
        for (int col = 0; col < glyph.width; ++col) {
          if (((glyph.rows[row] >> (4 - col)) & 1u) == 0) continue;
          const long long gu = u + col * s, gv = v0 + row * s;
          // One font pixel: an s x s block, clipped to the image.
          const long long bx0 = vertical ? x + gv : x + gu, by0 = vertical ? y - gu - s + 1 : y + gv;
          const int x0 = clipped(bx0, img.width), x1 = clipped(bx0 + s, img.width);
          const int y0 = clipped(by0, img.height), y1 = clipped(by0 + s, img.height);
          for (int py = y0; py < y1; ++py)
            for (int px = x0; px < x1; ++px) img.set(px, py, color);
        }
      u += (glyph.width + 1) * s;
    }
  }
}

void draw_line(Image& img, double x0, double y0, double x1, double y1, Rgb color, double width) {
  if (!finite(x0, y0) || !finite(x1, y1) || !std::isfinite(width) || img.width <= 0 || img.height <= 0) return;
  const double hw = 0.5 * std::clamp(width, 0.1, 1000.0), m = hw + 1.0;
  const Rect ir = image_rect(img);
  if (!clip_segment(x0, y0, x1, y1, -m, -m, img.width + m, img.height + m)) return;
  const Rect box{static_cast<int>(std::floor(std::min(x0, x1) - m)), static_cast<int>(std::floor(std::min(y0, y1) - m)),
                 static_cast<int>(std::ceil(std::max(x0, x1) + m)) + 1, static_cast<int>(std::ceil(std::max(y0, y1) + m)) + 1};
  Mask mask(intersect(box, ir));
  mask.segment(x0, y0, x1, y1, hw);
  mask.composite(img, color);
}

Image plot(const Axes& axes, int width, int height) {
  Image img(clamp_size(width), clamp_size(height));
  render_axes(img, image_rect(img), axes);
  return img;
}

Image plot_grid(const std::vector<Axes>& panels, int columns, int panel_width, int panel_height, const std::string& title) {
  const int cols = std::clamp(columns, 1, 1 << 14);
  const int pw = clamp_size(panel_width), ph = clamp_size(panel_height);
  const long long rows = std::max(1LL, (static_cast<long long>(panels.size()) + cols - 1) / cols);
  const int total_w = clamp_size(static_cast<int>(std::min(static_cast<long long>(cols) * pw, 1LL << 14)));
  const int s = base_scale(pw, ph);
  int ts = 2 * s;
  std::string t = title;
  if (text_width(t, ts) > total_w - 12 * s) ts = s;
  t = fit_text(t, total_w - 12 * s, ts);
  const int title_h = t.empty() ? 0 : 8 * s + text_height(t, ts) + 2 * s;
  Image img(total_w, clamp_size(static_cast<int>(std::min(title_h + rows * ph, 1LL << 14))));
  if (!t.empty()) draw_text(img, total_w / 2, 8 * s, t, kText, ts, 0);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const long long c = static_cast<long long>(i % static_cast<std::size_t>(cols));
    const long long r = static_cast<long long>(i / static_cast<std::size_t>(cols));
    if (title_h + r * ph >= img.height) break;
    if (c * pw >= img.width) continue;
    const Rect outer{static_cast<int>(c * pw), static_cast<int>(title_h + r * ph), static_cast<int>((c + 1) * pw),
                     static_cast<int>(title_h + (r + 1) * ph)};
    render_axes(img, outer, panels[i]);
  }
  return img;
}

namespace {

double bar_value(const Bars& bars, std::size_t i) { return i < bars.values.size() ? bars.values[i] : std::nan(""); }

/// The value axis over [vmin, vmax] (which include 0), up to y_max when it is given.
Axis bar_value_axis(const Bars& bars, double vmin, double vmax, int px, int s) {
  double lo = vmin, hi = vmax;
  if (bars.y_max && std::isfinite(*bars.y_max) && *bars.y_max > lo) {
    hi = *bars.y_max;
  } else {
    // Headroom above the tallest bar for its annotation.
    const bool annotated = !bars.annotations.empty();
    const double room = (annotated ? 9.0 * s + 8.0 * s : 6.0 * s) / std::max(1, px);
    hi = vmax > 0.0 ? vmax / (1.0 - std::min(room, 0.5)) : (vmin < 0.0 ? 0.0 : 1.0);
    if (vmin < 0.0) lo = vmin - (vmax > 0.0 ? hi - vmax : -vmin * std::min(room, 0.5) * 2.0);
  }
  const auto r = usable_range(lo, hi);
  return linear_axis(r.first, r.second, px, 45.0 * s, false, height_room(s));
}

/// A bar's annotation above its top (below a negative bar), or inside the bar when there is no room.
void draw_bar_annotation(Image& img, const Panel& p, const std::string& a, double cx, double top, double base,
                         bool down, int s) {
  const int th = 7 * s, g = 3 * s;
  int ty = down ? static_cast<int>(std::lround(top)) + g : static_cast<int>(std::lround(top)) - g - th;
  Rgb col = kText;
  if (!down && ty < p.T + 2 * s) {  // no room above: inside the bar, in white when it is tall enough
    ty = static_cast<int>(std::lround(top)) + g;
    if (std::lround(base) - std::lround(top) >= th + 2 * g) col = {255, 255, 255};
  } else if (down && ty + th > p.B - 2 * s) {
    ty = static_cast<int>(std::lround(top)) - g - th;
    if (std::lround(top) - std::lround(base) >= th + 2 * g) col = {255, 255, 255};
  }
  draw_text(img, static_cast<int>(std::floor(cx)), ty, a, col, s, 0);
}

/// Bar i in its slot, from `base` to its value, with its annotation.
void draw_bar(Image& img, const Panel& p, const Axis& y, const Bars& bars, std::size_t i, double slot, double base,
              int s) {
  const Rect pr = p.plot_rect();
  const double cx = p.L + 0.5 + slot * (static_cast<double>(i) + 0.5);
  const double half = std::max(0.5, 0.35 * slot);
  const int bx0 = static_cast<int>(std::lround(cx - half)), bx1 = std::max(bx0 + 1, static_cast<int>(std::lround(cx + half)));
  const double v = bar_value(bars, i);
  double top = base;
  if (std::isfinite(v)) {
    const double yv = std::clamp(p.py(y, v), p.T - 1.0, p.B + 1.0);
    top = yv;
    const int y0 = static_cast<int>(std::lround(std::min(yv, base))), y1 = static_cast<int>(std::lround(std::max(yv, base)));
    fill_rect(img, bx0, y0, bx1, std::max(y1, y0 + (v != 0.0 ? 1 : 0)), bars.color, 1.0, &pr);
  }
  if (i < bars.annotations.size() && !bars.annotations[i].empty())
    draw_bar_annotation(img, p, bars.annotations[i], cx, top, base, std::isfinite(v) && v < 0.0, s);
}

/// Category labels under the bars; when they would touch, only every k-th is shown.
void draw_category_labels(Image& img, const Panel& p, const std::vector<std::string>& categories, std::size_t n,
                          double slot, int s) {
  int need = 0;
  for (const std::string& c : categories) need = std::max(need, text_width(c, s) + 6 * s);
  int every = 1;
  while (every < static_cast<int>(n) && every * slot < need) ++every;
  for (std::size_t i = 0; i < categories.size(); ++i) {
    if (static_cast<int>(i) % every != 0) continue;
    const int cx = static_cast<int>(std::floor(p.L + 0.5 + slot * (static_cast<double>(i) + 0.5)));
    fill_rect(img, cx, p.B + 1, cx + 1, p.B + 1 + p.tick(), kFrame);
    const std::string label = fit_text(categories[i], std::max(need - 6 * s, 1), s);
    const int w = text_width(label, s);
    const int left = std::clamp(cx - w / 2, p.outer.x0, std::max(p.outer.x0, p.outer.x1 - w));
    draw_text(img, left, p.B + 1 + p.tick() + s, label, kTickText, s, -1);
  }
}

}  // namespace

Image bar_chart(const Bars& bars, int width, int height) {
  Image img(clamp_size(width), clamp_size(height));
  const std::size_t n = std::max(bars.categories.size(), bars.values.size());
  double vmin = 0.0, vmax = 0.0;
  for (double v : bars.values)
    if (std::isfinite(v)) {
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
  Panel p;
  p.outer = image_rect(img);
  p.title = bars.title;
  p.x_label = bars.x_label;
  p.y_label = bars.y_label;
  const int s = base_scale(img.width, img.height);
  Axis x, y;
  layout(
      p, n > 0, [&](int px) { return bar_value_axis(bars, vmin, vmax, px, s); }, y, [&](int) { return Axis{}; }, x,
      6 * s);
  draw_grid(img, p, nullptr, y);
  const double slot = n > 0 ? static_cast<double>(p.R - p.L) / static_cast<double>(n) : 1.0;
  const double base = p.py(y, std::clamp(0.0, y.lo, y.hi));
  for (std::size_t i = 0; i < n; ++i) draw_bar(img, p, y, bars, i, slot, base, s);
  draw_axes(img, p, nullptr, y);
  draw_category_labels(img, p, bars.categories, n, slot, s);
  draw_title_and_labels(img, p);
  return img;
}

namespace {

using HistogramGroups = std::vector<std::pair<std::string, std::vector<double>>>;

bool binned(double v, bool log_x) { return std::isfinite(v) && (!log_x || v > 0.0); }
double bin_axis_value(double v, bool log_x) { return log_x ? std::log10(v) : v; }

/// The x range of the bins, over every group's binned values.
std::pair<double, double> histogram_range(const HistogramGroups& groups, bool log_x) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& g : groups)
    for (double v : g.second)
      if (binned(v, log_x)) {
        lo = std::min(lo, bin_axis_value(v, log_x));
        hi = std::max(hi, bin_axis_value(v, log_x));
      }
  std::pair<double, double> xr = std::isfinite(lo) ? usable_range(lo, hi) : std::pair{0.0, 1.0};
  if (std::isfinite(lo) && lo == hi) xr = log_x ? std::pair{lo - 0.5, hi + 0.5} : usable_range(lo, hi);
  if (log_x) xr = {std::clamp(xr.first, -300.0, 299.0), std::clamp(xr.second, -299.0, 300.0)};
  return xr;
}

struct HistogramBins {
  std::pair<double, double> xr;          ///< on the axis, so in log10 with log_x
  int nb = 1;                            ///< number of bins
  std::vector<std::vector<int>> counts;  ///< per group and bin
  std::vector<int> totals;               ///< per group
  int max_count = 0;
};

/// Every group's values in shared bins.
HistogramBins bin_groups(const HistogramGroups& groups, int nb, bool log_x) {
  HistogramBins h;
  h.xr = histogram_range(groups, log_x);
  h.nb = nb;
  h.counts.assign(groups.size(), std::vector<int>(static_cast<std::size_t>(nb), 0));
  h.totals.assign(groups.size(), 0);
  for (std::size_t gi = 0; gi < groups.size(); ++gi)
    for (double v : groups[gi].second) {
      if (!binned(v, log_x)) continue;
      const double t = (bin_axis_value(v, log_x) - h.xr.first) / (h.xr.second - h.xr.first);
      const int b = static_cast<int>(std::clamp(std::floor(t * nb), 0.0, nb - 1.0));
      h.max_count = std::max(h.max_count, ++h.counts[gi][static_cast<std::size_t>(b)]);
      ++h.totals[gi];
    }
  return h;
}

void layout_histogram(Panel& p, Axis& x, Axis& y, const HistogramBins& h, bool log_x, int s) {
  layout(
      p, true,
      [&](int px) {
        const double hi_c = std::max(1.0, h.max_count * 1.08);
        return linear_axis(0.0, hi_c, px, 45.0 * s, true, height_room(s));
      },
      y,
      [&](int px) {
        return log_x ? log_axis(h.xr.first, h.xr.second, px, width_room(s))
                     : linear_axis(h.xr.first, h.xr.second, px, 80.0 * s, false, width_room(s));
      },
      x, 24 * s);
}

/// The pixel column of the left edge of bin b.
double bin_edge(const Panel& p, const Axis& x, const HistogramBins& h, int b) {
  return p.px(x, h.xr.first + (h.xr.second - h.xr.first) * b / h.nb);
}

/// Marks [x0, x1) x [y0, y1), clipped to the plot frame, in the plot's occupancy grid.
void mark_rect(std::vector<std::uint8_t>& occupied, const Panel& p, int x0, int y0, int x1, int y1) {
  const std::size_t pw = static_cast<std::size_t>(p.R - p.L + 1);
  for (int yy = std::max(y0, p.T); yy < std::min(y1, p.B + 1); ++yy)
    for (int xx = std::max(x0, p.L); xx < std::min(x1, p.R + 1); ++xx)
      occupied[static_cast<std::size_t>(yy - p.T) * pw + static_cast<std::size_t>(xx - p.L)] = 1;
}

/// Group gi of ng as solid bars, each taking its share of the bin.
void draw_side_by_side_group(Image& img, const Panel& p, const Axis& x, const Axis& y, const HistogramBins& h,
                             std::size_t gi, std::size_t ng, Rgb color, std::vector<std::uint8_t>& occupied) {
  const Rect pr = p.plot_rect();
  const double base = p.py(y, 0.0);
  for (int b = 0; b < h.nb; ++b) {
    const int c = h.counts[gi][static_cast<std::size_t>(b)];
    if (c <= 0) continue;
    const double top = p.py(y, c);
    const double e0 = bin_edge(p, x, h, b), e1 = bin_edge(p, x, h, b + 1);
    const double inner = (e1 - e0) * 0.85, w = inner / static_cast<double>(ng);
    const double x0 = e0 + (e1 - e0 - inner) / 2 + w * static_cast<double>(gi);
    const int ix0 = static_cast<int>(std::lround(x0)), ix1 = std::max(ix0 + 1, static_cast<int>(std::lround(x0 + w)));
    const int iy0 = static_cast<int>(std::lround(top)), iy1 = static_cast<int>(std::lround(base));
    fill_rect(img, ix0, iy0, ix1, iy1, color, 1.0, &pr);
    mark_rect(occupied, p, ix0, iy0, ix1, iy1);
  }
}

/// Group gi as a translucent fill and a 1-pixel step outline on pixel centers.
void draw_overlay_group(Image& img, const Panel& p, const Axis& x, const Axis& y, const HistogramBins& h,
                        std::size_t gi, Rgb color, std::vector<std::uint8_t>& occupied) {
  const Rect pr = p.plot_rect();
  Mask outline(pr);
  Mask fill(pr);
  const double base = p.py(y, 0.0);
  double prev_top = base;
  for (int b = 0; b < h.nb; ++b) {
    const int c = h.counts[gi][static_cast<std::size_t>(b)];
    const double top = c > 0 ? p.py(y, c) : base;
    const double e0 = bin_edge(p, x, h, b), e1 = bin_edge(p, x, h, b + 1);
    const double cx0 = std::floor(e0) + 0.5, cx1 = std::floor(e1) + 0.5, ct = std::floor(top) + 0.5, cb = std::floor(base) + 0.5;
    if (c > 0) {
      for (int yy = static_cast<int>(std::floor(top)); yy <= static_cast<int>(std::floor(base)); ++yy)
        fill.segment(cx0, yy + 0.5, cx1, yy + 0.5, 0.5);
      outline.segment(cx0, ct, cx1, ct, 0.5);
    }
    const double pt = std::floor(prev_top) + 0.5;
    if (pt != ct) outline.segment(cx0, std::min(pt, ct), cx0, std::max(pt, ct), 0.5);
    if (b == h.nb - 1 && c > 0) outline.segment(cx1, ct, cx1, cb, 0.5);
    prev_top = top;
  }
  fill.composite(img, color, 0.3);
  outline.composite(img, color);
  mark(occupied, p, fill);
}

}  // namespace

Image histogram(const std::string& title, const std::string& x_label, const HistogramGroups& groups, int bins,
                int width, int height, bool log_x, HistogramLayout hist_layout) {
  Image img(clamp_size(width), clamp_size(height));
  const HistogramBins h = bin_groups(groups, std::clamp(bins, 1, 10000), log_x);
  Panel p;
  p.outer = image_rect(img);
  p.title = title;
  p.x_label = x_label;
  p.y_label = "count";
  const int s = base_scale(img.width, img.height);
  Axis x, y;
  layout_histogram(p, x, y, h, log_x, s);
  draw_grid(img, p, &x, y);
  const Rect pr = p.plot_rect();
  std::vector<std::uint8_t> occupied(static_cast<std::size_t>(pr.w()) * static_cast<std::size_t>(pr.h()), 0);
  std::vector<LegendEntry> legend;
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const Rgb color = palette(static_cast<int>(gi));
    switch (hist_layout) {
      case HistogramLayout::Overlay: draw_overlay_group(img, p, x, y, h, gi, color, occupied); break;
      case HistogramLayout::SideBySide:
        draw_side_by_side_group(img, p, x, y, h, gi, groups.size(), color, occupied);
        break;
    }
    legend.push_back({groups[gi].first + " (n=" + std::to_string(h.totals[gi]) + ")", color,
                      hist_layout == HistogramLayout::Overlay ? LegendEntry::Kind::Box : LegendEntry::Kind::SolidBox, 1.0});
  }
  draw_axes(img, p, &x, y);
  draw_legend(img, p, legend, occupied);
  draw_title_and_labels(img, p);
  return img;
}

}  // namespace catchsim
