#include "catchsim/viz/canvas.hpp"

#include <cairo-pdf.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include "catchsim/experiments/store.hpp"

namespace catchsim {
namespace {

constexpr double kMaxCoordinate = 1e6;  // cairo's 24.8 fixed point overflows near 8e6
constexpr const char* kFont = "DejaVu Sans";

bool finite(Point p) { return std::isfinite(p.x) && std::isfinite(p.y); }
double clamp_coordinate(double v) { return std::clamp(v, -kMaxCoordinate, kMaxCoordinate); }
Point clamp_point(Point p) { return {clamp_coordinate(p.x), clamp_coordinate(p.y)}; }
double safe_length(double v) { return std::isfinite(v) && v > 0.0 ? std::min(v, kMaxCoordinate) : 0.0; }

Color safe_color(Color c) {
  c.alpha = std::isfinite(c.alpha) ? std::clamp(c.alpha, 0.0, 1.0) : 0.0;
  return c;
}

Stroke safe_stroke(Stroke s) {
  s.color = safe_color(s.color);
  s.width = safe_length(s.width);
  double on = 0.0;
  for (double& d : s.dash) {
    d = safe_length(d);
    on += d;
  }
  if (on <= 0.0) s.dash.clear();  // all-zero dashes draw nothing in cairo and are invalid in SVG
  return s;
}

/// v to 0.01 units, without trailing zeros: the SVG's numbers and the digest's. Integer arithmetic,
/// not printf: a figure of many throws has hundreds of thousands of them.
void append_number(std::string& out, double v) {
  const long long n = std::llround(std::clamp(v, -1e12, 1e12) * 100.0);
  if (n < 0) out += '-';
  const unsigned long long a = static_cast<unsigned long long>(n < 0 ? -n : n);
  out += std::to_string(a / 100);
  const unsigned frac = static_cast<unsigned>(a % 100);
  if (frac != 0) {
    out += '.';
    out += static_cast<char>('0' + frac / 10);
    if (frac % 10 != 0) out += static_cast<char>('0' + frac % 10);
  }
}

std::string number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

std::string hex_color(Color c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}


/// The one font setup both measurement and drawing use: no hinting, so advances scale exactly.
void set_font(cairo_t* cr, const TextStyle& style) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         style.bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, style.size);
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, options);
  cairo_font_options_destroy(options);
}

double anchor_shift(Anchor a, double width) {
  return a == Anchor::Start ? 0.0 : a == Anchor::Middle ? -0.5 * width : -width;
}

void set_source(cairo_t* cr, Color c) { cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, c.alpha); }

void apply_stroke(cairo_t* cr, const Stroke& s) {
  set_source(cr, s.color);
  cairo_set_line_width(cr, s.width);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, s.dash.empty() ? CAIRO_LINE_CAP_ROUND : CAIRO_LINE_CAP_BUTT);
  cairo_set_dash(cr, s.dash.data(), static_cast<int>(s.dash.size()), 0.0);
}

/// Draws the list on a cairo context whose user space is the drawing's units.
void draw_cairo(cairo_t* cr, const Drawing& d) {
  using Kind = Drawing::Item::Kind;
  set_source(cr, {255, 255, 255});
  cairo_paint(cr);
  for (const Drawing::Item& it : d.items()) {
    switch (it.kind) {
      case Kind::Clip:
        cairo_save(cr);
        cairo_rectangle(cr, it.box.x, it.box.y, it.box.w, it.box.h);
        cairo_clip(cr);
        break;
      case Kind::Unclip:
        cairo_restore(cr);
        break;
      case Kind::Text: {
        set_font(cr, it.style);
        cairo_text_extents_t e;
        cairo_text_extents(cr, it.text.c_str(), &e);
        cairo_save(cr);
        cairo_translate(cr, it.points[0].x, it.points[0].y);
        cairo_rotate(cr, it.style.angle * 3.14159265358979323846 / 180.0);
        cairo_move_to(cr, anchor_shift(it.style.anchor, e.x_advance), 0.0);
        set_source(cr, it.style.color);
        cairo_show_text(cr, it.text.c_str());
        cairo_new_path(cr);
        cairo_restore(cr);
        break;
      }
      case Kind::Path:
      case Kind::Circle:
        if (it.kind == Kind::Circle) {
          cairo_new_sub_path(cr);
          cairo_arc(cr, it.points[0].x, it.points[0].y, it.radius, 0.0, 2.0 * 3.14159265358979323846);
        } else {
          cairo_move_to(cr, it.points[0].x, it.points[0].y);
          for (std::size_t i = 1; i < it.points.size(); ++i) cairo_line_to(cr, it.points[i].x, it.points[i].y);
          if (it.closed) cairo_close_path(cr);
        }
        if (it.fill.alpha > 0.0) {
          set_source(cr, it.fill);
          cairo_fill_preserve(cr);
        }
        if (it.stroke.width > 0.0 && it.stroke.color.alpha > 0.0) {
          apply_stroke(cr, it.stroke);
          cairo_stroke_preserve(cr);
        }
        cairo_new_path(cr);
        break;
    }
  }
}

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("cairo: ") + what + ": " + cairo_status_to_string(status));
}

}  // namespace

Drawing::Drawing(double width, double height)
    : width_(std::isfinite(width) && width >= 1.0 ? std::min(width, 16384.0) : 1.0),
      height_(std::isfinite(height) && height >= 1.0 ? std::min(height, 16384.0) : 1.0) {}

void Drawing::polyline(const std::vector<Point>& points, const Stroke& stroke) {
  digest_.clear();
  const Stroke s = safe_stroke(stroke);
  if (s.width <= 0.0 || s.color.alpha <= 0.0) return;
  std::vector<Point> piece;
  auto flush = [&] {
    if (piece.size() >= 2) {
      Item it;
      it.kind = Item::Kind::Path;
      it.points = std::move(piece);
      it.stroke = s;
      items_.push_back(std::move(it));
    }
    piece.clear();
  };
  for (const Point& p : points) {
    if (finite(p)) piece.push_back(clamp_point(p));
    else flush();
  }
  flush();
}

void Drawing::polygon(const std::vector<Point>& points, Color fill, const Stroke& stroke) {
  digest_.clear();
  if (points.size() < 2 || !std::all_of(points.begin(), points.end(), finite)) return;
  Item it;
  it.kind = Item::Kind::Path;
  for (const Point& p : points) it.points.push_back(clamp_point(p));
  it.closed = true;
  it.fill = safe_color(fill);
  it.stroke = safe_stroke(stroke);
  items_.push_back(std::move(it));
}

void Drawing::rect(const Rect& r, Color fill, const Stroke& stroke) {
  polygon({{r.x, r.y}, {r.x + r.w, r.y}, {r.x + r.w, r.y + r.h}, {r.x, r.y + r.h}}, fill, stroke);
}

void Drawing::circle(Point centre, double radius, Color fill, const Stroke& stroke) {
  digest_.clear();
  if (!finite(centre) || !(safe_length(radius) > 0.0)) return;
  Item it;
  it.kind = Item::Kind::Circle;
  it.points = {clamp_point(centre)};
  it.radius = safe_length(radius);
  it.fill = safe_color(fill);
  it.stroke = safe_stroke(stroke);
  items_.push_back(std::move(it));
}

void Drawing::text(Point at, const std::string& text, const TextStyle& style) {
  digest_.clear();
  const std::string clean = clean_text(text);
  if (!finite(at) || clean.empty() || !(safe_length(style.size) > 0.0)) return;
  Item it;
  it.kind = Item::Kind::Text;
  it.points = {clamp_point(at)};
  it.text = clean;
  it.style = style;
  it.style.size = std::min(style.size, 1000.0);
  it.style.angle = std::isfinite(style.angle) ? std::fmod(style.angle, 360.0) : 0.0;
  it.style.color = safe_color(style.color);
  items_.push_back(std::move(it));
}

void Drawing::clip(const Rect& r) {
  digest_.clear();
  Item it;
  it.kind = Item::Kind::Clip;
  const Point a = finite({r.x, r.y}) ? clamp_point({r.x, r.y}) : Point{};
  it.box = {a.x, a.y, safe_length(r.w), safe_length(r.h)};
  items_.push_back(it);
  ++open_clips_;
}

void Drawing::unclip() {
  digest_.clear();
  if (open_clips_ == 0) return;  // an unmatched unclip would pop state that is not a clip
  Item it;
  it.kind = Item::Kind::Unclip;
  items_.push_back(it);
  --open_clips_;
}

std::string Drawing::digest() const {
  if (!digest_.empty()) return digest_;
  std::string canon;
  append_number(canon, width_);
  canon += ' ';
  append_number(canon, height_);
  auto color = [&](Color c) {
    canon += hex_color(c) + '/';
    append_number(canon, c.alpha);
  };
  for (const Item& it : items_) {
    canon += '\n';
    canon += std::to_string(static_cast<int>(it.kind));
    for (const Point& p : it.points) {
      canon += ' ';
      append_number(canon, p.x);
      canon += ',';
      append_number(canon, p.y);
    }
    canon += it.closed ? " z " : " - ";
    color(it.fill);
    canon += ' ';
    color(it.stroke.color);
    canon += ' ';
    append_number(canon, it.stroke.width);
    for (double d : it.stroke.dash) {
      canon += ':';
      append_number(canon, d);
    }
    canon += ' ';
    append_number(canon, it.radius);
    canon += ' ' + it.text + ' ';
    append_number(canon, it.style.size);
    canon += it.style.bold ? "b" : "n";
    canon += std::to_string(static_cast<int>(it.style.anchor)) + ' ';
    append_number(canon, it.style.angle);
    color(it.style.color);
    for (double v : {it.box.x, it.box.y, it.box.w, it.box.h}) {
      canon += ' ';
      append_number(canon, v);
    }
  }
  digest_ = content_hash(canon);
  return digest_;
}

std::string clean_text(const std::string& text) {
  std::string out;
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    int len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = len > 0 && i + static_cast<std::size_t>(len) <= n;
    std::uint32_t cp = len == 1 ? c : len == 2 ? c & 0x1Fu : len == 3 ? c & 0x0Fu : c & 0x07u;
    for (int k = 1; ok && k < len; ++k) {
      ok = (s[i + static_cast<std::size_t>(k)] & 0xC0) == 0x80;
      cp = cp << 6 | (s[i + static_cast<std::size_t>(k)] & 0x3Fu);
    }
    // Overlong forms, surrogates and code points beyond Unicode are not UTF-8; controls are not text.
    const std::uint32_t least[] = {0, 0, 0x80, 0x800, 0x10000};
    ok = ok && cp >= least[len] && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF) && cp >= 0x20 && cp != 0x7F &&
         !(cp >= 0x80 && cp < 0xA0);
    if (ok) out.append(text, i, static_cast<std::size_t>(len));
    else out += '?';
    i += ok ? static_cast<std::size_t>(len) : 1;
  }
  return out;
}

double text_width(const std::string& text, double size, bool bold) {
  // One measuring context for the process; cairo contexts are not thread-safe, hence the lock.
  static std::mutex mutex;
  static cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  static cairo_t* cr = cairo_create(surface);
  const std::string clean = clean_text(text);
  if (clean.empty() || !(safe_length(size) > 0.0)) return 0.0;
  std::lock_guard<std::mutex> lock(mutex);
  TextStyle style;
  style.size = std::min(size, 1000.0);
  style.bold = bold;
  set_font(cr, style);
  cairo_text_extents_t e;
  cairo_text_extents(cr, clean.c_str(), &e);
  return e.x_advance;
}

std::string render_svg(const Drawing& d) {
  using Kind = Drawing::Item::Kind;
  const std::string digest = d.digest();
  // Clip ids carry the digest: several figures inline in one HTML page must not share an id.
  const std::string id_prefix = "c" + digest.substr(digest.size() - 10) + "-";
  std::string out;
  out.reserve(64 * d.items().size() + 512);
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + number(d.width()) + "\" height=\"" +
         number(d.height()) + "\" viewBox=\"0 0 " + number(d.width()) + " " + number(d.height()) +
         "\" font-family=\"DejaVu Sans, Verdana, sans-serif\" data-drawing=\"" + digest + "\">\n";
  out += "<metadata>drawing " + digest + "</metadata>\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  int clip_id = 0;
  auto paint = [&](const Drawing::Item& it) {
    out += " fill=\"";
    out += it.fill.alpha > 0.0 ? hex_color(it.fill) : "none";
    out += "\"";
    if (it.fill.alpha > 0.0 && it.fill.alpha < 1.0) out += " fill-opacity=\"" + number(it.fill.alpha) + "\"";
    if (it.stroke.width > 0.0 && it.stroke.color.alpha > 0.0) {
      out += " stroke=\"" + hex_color(it.stroke.color) + "\" stroke-width=\"" + number(it.stroke.width) + "\"";
      if (it.stroke.color.alpha < 1.0) out += " stroke-opacity=\"" + number(it.stroke.color.alpha) + "\"";
      if (it.stroke.dash.empty()) {
        out += " stroke-linecap=\"round\"";
      } else {
        out += " stroke-dasharray=\"";
        for (std::size_t i = 0; i < it.stroke.dash.size(); ++i) out += (i ? "," : "") + number(it.stroke.dash[i]);
        out += "\"";
      }
      out += " stroke-linejoin=\"round\"";
    }
    out += "/>\n";
  };
  for (const Drawing::Item& it : d.items()) {
    switch (it.kind) {
      case Kind::Clip: {
        const std::string id = id_prefix + std::to_string(clip_id++);
        out += "<clipPath id=\"" + id + "\"><rect x=\"" + number(it.box.x) + "\" y=\"" + number(it.box.y) +
               "\" width=\"" + number(it.box.w) + "\" height=\"" + number(it.box.h) + "\"/></clipPath>\n<g clip-path=\"url(#" +
               id + ")\">\n";
        break;
      }
      case Kind::Unclip:
        out += "</g>\n";
        break;
      case Kind::Text: {
        const Point p = it.points[0];
        out += "<text x=\"" + number(p.x) + "\" y=\"" + number(p.y) + "\" font-size=\"" + number(it.style.size) + "\"";
        if (it.style.bold) out += " font-weight=\"bold\"";
        if (it.style.anchor != Anchor::Start)
          out += it.style.anchor == Anchor::Middle ? " text-anchor=\"middle\"" : " text-anchor=\"end\"";
        if (it.style.angle != 0.0)
          out += " transform=\"rotate(" + number(it.style.angle) + " " + number(p.x) + " " + number(p.y) + ")\"";
        out += " fill=\"" + hex_color(it.style.color) + "\"";
        if (it.style.color.alpha < 1.0) out += " fill-opacity=\"" + number(it.style.color.alpha) + "\"";
        out += ">" + xml_escape(it.text) + "</text>\n";
        break;
      }
      case Kind::Circle:
        out += "<circle cx=\"" + number(it.points[0].x) + "\" cy=\"" + number(it.points[0].y) + "\" r=\"" +
               number(it.radius) + "\"";
        paint(it);
        break;
      case Kind::Path: {
        out += it.closed ? "<polygon points=\"" : "<polyline points=\"";
        for (std::size_t i = 0; i < it.points.size(); ++i) {
          if (i) out += ' ';
          append_number(out, it.points[i].x);
          out += ',';
          append_number(out, it.points[i].y);
        }
        out += "\"";
        paint(it);
        break;
      }
    }
  }
  out += "</svg>\n";
  return out;
}

std::string render_pdf(const Drawing& d) {
  constexpr double kPointsPerUnit = 0.75;
  std::string out;
  cairo_surface_t* surface = cairo_pdf_surface_create_for_stream(append_to_string, &out, d.width() * kPointsPerUnit,
                                                                 d.height() * kPointsPerUnit);
  // Fixed dates: cairo would write the current time, and the same figure must give the same bytes.
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_MOD_DATE, "2000-01-01T00:00:00Z");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "catchsim");
  cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_KEYWORDS, ("drawing " + d.digest()).c_str());
  cairo_t* cr = cairo_create(surface);
  cairo_scale(cr, kPointsPerUnit, kPointsPerUnit);
  draw_cairo(cr, d);
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t finished = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  check(drawn, "drawing the PDF");
  check(finished, "writing the PDF");
  return out;
}

Image render_image(const Drawing& d, double scale) {
  if (!(std::isfinite(scale) && scale > 0.0)) scale = 1.0;
  const int w = std::max(1, static_cast<int>(std::lround(d.width() * std::min(scale, 8.0))));
  const int h = std::max(1, static_cast<int>(std::lround(d.height() * std::min(scale, 8.0))));
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(surface);
  cairo_scale(cr, static_cast<double>(w) / d.width(), static_cast<double>(h) / d.height());
  draw_cairo(cr, d);
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
  Image img;
  if (drawn == CAIRO_STATUS_SUCCESS && cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS) {
    img = Image(w, h);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    for (int y = 0; y < h; ++y) {
      // RGB24 is one native-endian 32-bit word per pixel, 0x00RRGGBB.
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
      std::uint8_t* dst = img.rgb.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w) * 3;
      for (int x = 0; x < w; ++x) {
        const std::uint32_t px = row[x];
        dst[3 * x] = static_cast<std::uint8_t>(px >> 16);
        dst[3 * x + 1] = static_cast<std::uint8_t>(px >> 8);
        dst[3 * x + 2] = static_cast<std::uint8_t>(px);
      }
    }
  }
  const cairo_status_t surface_status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  check(drawn, "drawing the image");
  check(surface_status, "the image surface");
  return img;
}

std::string render_png(const Drawing& d, double scale) {
  return encode_png(render_image(d, scale), {{"drawing", d.digest()}, {"Software", "catchsim"}});
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

}  // namespace catchsim
