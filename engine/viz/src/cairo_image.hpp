#pragma once
// Cairo drawing over an Image's pixels: the thumbnails' and the camera views' overlays.

#include <cairo.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "catchsim/viz/image.hpp"

namespace catchsim {

/// Cairo over an Image: the pixels are copied into an RGB24 surface and back by finish().
class CairoImage {
 public:
  explicit CairoImage(Image& image) : image_(image) {
    surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height);
    cairo_surface_flush(surface_);
    unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    for (int y = 0; y < image.height; ++y) {
      auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
      const std::uint8_t* src = image.rgb.data() + static_cast<std::size_t>(y) * image.width * 3;
      for (int x = 0; x < image.width; ++x, src += 3)
        row[x] = std::uint32_t{src[0]} << 16 | std::uint32_t{src[1]} << 8 | std::uint32_t{src[2]};
    }
    cairo_surface_mark_dirty(surface_);
    cr_ = cairo_create(surface_);
    // Fixed font rendering, whatever the fontconfig defaults: the same pixels everywhere.
    cairo_font_options_t* options = cairo_font_options_create();
    cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
    cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
    cairo_set_font_options(cr_, options);
    cairo_font_options_destroy(options);
  }
  ~CairoImage() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  CairoImage(const CairoImage&) = delete;
  CairoImage& operator=(const CairoImage&) = delete;

  cairo_t* cr() const { return cr_; }
  void color(Rgb c, double alpha = 1.0) const {
    cairo_set_source_rgba(cr_, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
  }
  /// Text with its baseline's left end at (x, y); returns its advance.
  double text(double x, double y, const std::string& s, double size, bool bold = false) const {
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr_, s.c_str(), &e);
    cairo_move_to(cr_, x, y);
    cairo_show_text(cr_, s.c_str());
    return e.x_advance;
  }
  /// Writes the drawing back into the image.
  void finish() {
    cairo_surface_flush(surface_);
    const unsigned char* data = cairo_image_surface_get_data(surface_);
    const int stride = cairo_image_surface_get_stride(surface_);
    for (int y = 0; y < image_.height; ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
      std::uint8_t* dst = image_.rgb.data() + static_cast<std::size_t>(y) * image_.width * 3;
      for (int x = 0; x < image_.width; ++x, dst += 3) {
        dst[0] = static_cast<std::uint8_t>(row[x] >> 16);
        dst[1] = static_cast<std::uint8_t>(row[x] >> 8);
        dst[2] = static_cast<std::uint8_t>(row[x]);
      }
    }
  }

 private:
  Image& image_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

}  // namespace catchsim
