#pragma once
/// An 8-bit RGB image and its PNG encoding (libpng), shared by the renderer and the plots.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace catchsim {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  ///< row-major from the top row, 3 bytes per pixel

  Image() = default;
  Image(int w, int h, Rgb fill = {255, 255, 255});
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  Rgb at(int x, int y) const;
  /// Ignores pixels outside the image.
  void set(int x, int y, Rgb c);
  /// Copies `src` with its top-left corner at (x, y), clipped.
  void blit(const Image& src, int x, int y);
};

/// PNG bytes of the image, with a tEXt chunk per (keyword, text) pair (Latin-1, keyword 1-79
/// characters); deterministic for the same pixels and text.
std::string encode_png(const Image& image, const std::vector<std::pair<std::string, std::string>>& text = {});
/// Writes the PNG; InputError naming the path when it cannot.
void write_png(const Image& image, const std::string& path);
/// Reads an 8-bit RGB or RGBA PNG (tests, contact sheets); InputError naming the path otherwise.
Image read_png(const std::string& path);

}  // namespace catchsim
