// The raster plot library: the built-in font, lines, line/scatter plots, bar charts, histograms,
// degenerate inputs and determinism. PLOT_SAMPLES (disabled) writes one of each to
// /tmp/plot_samples for looking at: --gtest_also_run_disabled_tests --gtest_filter=*PlotSamples*

#include "catchsim/viz/plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>

namespace catchsim {
namespace {

const Rgb kWhite{255, 255, 255}, kBlack{0, 0, 0};

/// Every character the font has its own glyph for: printable ASCII and three UTF-8 extras.
std::vector<std::string> supported_characters() {
  std::vector<std::string> chars;
  for (char c = 33; c < 127; ++c) chars.emplace_back(1, c);
  for (const char* extra : {"\xC2\xB0", "\xC2\xB1", "\xC2\xB5"}) chars.emplace_back(extra);
  return chars;
}

int count_not(const Image& img, Rgb background) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += img.at(x, y) == background ? 0 : 1;
  return n;
}

bool dark(Rgb c) { return c.r < 128 && c.g < 128 && c.b < 128; }

/// Bounding box of the pixels that differ from white: {x0, y0, x1, y1} inclusive, or all -1.
std::array<int, 4> ink_box(const Image& img) {
  std::array<int, 4> b{-1, -1, -1, -1};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      if (img.at(x, y) == kWhite) continue;
      if (b[0] < 0) b = {x, y, x, y};
      b = {std::min(b[0], x), std::min(b[1], y), std::max(b[2], x), std::max(b[3], y)};
    }
  return b;
}

TEST(PlotFont, EverySupportedCharacterDrawsAndGlyphsDiffer) {
  std::map<std::vector<std::uint8_t>, std::string> seen;
  for (const std::string& ch : supported_characters()) {
    Image img(16, 16);
    draw_text(img, 2, 2, ch, kBlack, 1);
    EXPECT_GT(count_not(img, kWhite), 0) << "'" << ch << "' draws nothing";
    EXPECT_GT(text_width(ch), 0) << ch;
    EXPECT_LE(text_width(ch), 5) << ch;
    const auto [it, inserted] = seen.emplace(img.rgb, ch);
    EXPECT_TRUE(inserted) << "'" << ch << "' looks the same as '" << it->second << "'";
  }
  // A space draws nothing but takes room; a character the font lacks draws a box, not nothing.
  Image space(16, 16);
  draw_text(space, 2, 2, " ", kBlack);
  EXPECT_EQ(count_not(space, kWhite), 0);
  EXPECT_GT(text_width(" "), 0);
  EXPECT_GT(text_width("a b"), text_width("ab"));
  Image unknown(16, 16);
  draw_text(unknown, 2, 2, "\xE2\x82\xAC", kBlack);  // the euro sign
  EXPECT_GT(count_not(unknown, kWhite), 0);
}

TEST(PlotFont, ScaleAlignmentAndRotation) {
  const std::string text = "Time [s]";
  EXPECT_EQ(text_width(text, 3), 3 * text_width(text, 1));
  EXPECT_EQ(text_height(text, 2), 18);
  EXPECT_EQ(text_height("a\nb", 1), 20);
  EXPECT_EQ(text_width("abc\nx"), text_width("abc"));

  // Left, centred and right alignment put the same ink at different places.
  const int w = text_width(text, 2);
  for (int align : {-1, 0, 1}) {
    Image img(200, 40);
    draw_text(img, 100, 10, text, kBlack, 2, align);
    const auto box = ink_box(img);
    const int expected_left = align < 0 ? 100 : align == 0 ? 100 - w / 2 : 100 - w;
    EXPECT_EQ(box[0], expected_left) << align;
    EXPECT_EQ(box[2] - box[0] + 1, w) << align;
    EXPECT_EQ(box[1], 10) << align;
  }
  // Vertical text is tall and narrow, reads upwards from y, and is the horizontal text turned.
  Image h(100, 20), v(20, 100);
  draw_text(h, 0, 0, text, kBlack);
  draw_text(v, 0, 99, text, kBlack, 1, -1, true);
  const auto hb = ink_box(h), vb = ink_box(v);
  EXPECT_EQ(vb[3] - vb[1], hb[2] - hb[0]);
  EXPECT_EQ(vb[2] - vb[0], hb[3] - hb[1]);
  EXPECT_EQ(vb[3], 99);
  for (int y = 0; y < h.height; ++y)
    for (int x = 0; x < h.width; ++x) EXPECT_EQ(h.at(x, y) == kBlack, v.at(y, 99 - x) == kBlack) << x << "," << y;

  // Drawing off the image edges is clipped, never out of bounds.
  Image small(8, 8);
  draw_text(small, -20, -3, "clipped text", kBlack, 4);
  draw_text(small, 5, 5, "clipped text", kBlack, 4, 1, true);
  draw_text(small, 1 << 30, -(1 << 30), "far away", kBlack, 64);
  SUCCEED();
}

TEST(PlotLine, DrawsAntiAliasedAndClipsSafely) {
  Image img(50, 50);
  draw_line(img, 5.5, 25.5, 44.5, 25.5, kBlack, 1.0);
  EXPECT_EQ(img.at(25, 25), kBlack);
  EXPECT_EQ(img.at(25, 23), kWhite);
  draw_line(img, 5, 5, 45, 45, {200, 0, 0}, 3.0);
  EXPECT_FALSE(img.at(25, 25) == kWhite);

  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  Image clip(40, 30);
  draw_line(clip, -1e300, 15.5, 1e300, 15.5, kBlack, 2.0);  // across the whole image
  EXPECT_FALSE(clip.at(0, 15) == kWhite);
  EXPECT_FALSE(clip.at(39, 15) == kWhite);
  const std::vector<std::uint8_t> before = clip.rgb;
  draw_line(clip, nan, 1, 5, 5, kBlack);
  draw_line(clip, 0, 0, inf, 5, kBlack);
  draw_line(clip, 1e9, 1e9, 2e9, 2e9, kBlack, 5);
  draw_line(clip, -1e308, -1e308, 1e308, 1e308, kBlack);
  draw_line(clip, 5, 5, 10, 10, kBlack, nan);
  EXPECT_EQ(clip.rgb, before);
}

/// The plot frame: the two columns and two rows with the longest runs of the frame color.
struct Frame {
  int left, right, top, bottom;
};
Frame find_frame(const Image& img) {
  const Rgb frame{90, 90, 90};
  std::vector<int> cols(static_cast<std::size_t>(img.width)), rows(static_cast<std::size_t>(img.height));
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y) == frame) {
        ++cols[static_cast<std::size_t>(x)];
        ++rows[static_cast<std::size_t>(y)];
      }
  auto two_largest = [](const std::vector<int>& v) {
    std::vector<int> idx(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) idx[i] = static_cast<int>(i);
    std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return v[static_cast<std::size_t>(a)] > v[static_cast<std::size_t>(b)]; });
    return std::pair{std::min(idx[0], idx[1]), std::max(idx[0], idx[1])};
  };
  const auto [l, r] = two_largest(cols);
  const auto [t, b] = two_largest(rows);
  return {l, r, t, b};
}

TEST(PlotAxes, LineOfYEqualsXRunsAlongTheDiagonal) {
  Axes axes;
  axes.title = "y = x";
  axes.x_label = "x";
  axes.y_label = "y";
  axes.legend = false;
  Series s{"y=x", {}, {}, kBlack};
  for (int i = 0; i <= 100; ++i) {
    s.x.push_back(i / 100.0);
    s.y.push_back(i / 100.0);
  }
  axes.series = {s};
  axes.x_range = std::pair{0.0, 1.0};
  axes.y_range = std::pair{0.0, 1.0};
  const Image img = plot(axes, 400, 300);
  ASSERT_EQ(img.width, 400);
  ASSERT_EQ(img.height, 300);
  const Frame f = find_frame(img);
  ASSERT_GT(f.right - f.left, 200);
  ASSERT_GT(f.bottom - f.top, 150);
  // Every interior column has a dark pixel within 3 px of the diagonal.
  for (int x = f.left + 3; x <= f.right - 3; ++x) {
    const double t = (x + 0.5 - f.left) / (f.right - f.left);
    const int expected_y = static_cast<int>(std::lround(f.bottom - t * (f.bottom - f.top)));
    bool found = false;
    for (int y = expected_y - 3; y <= expected_y + 3; ++y) found = found || dark(img.at(x, y));
    EXPECT_TRUE(found) << "no line near (" << x << ", " << expected_y << ")";
  }
  // Nothing dark in the far corners (top-left and bottom-right quarter-squares) of the plot area.
  const int qw = (f.right - f.left) / 4, qh = (f.bottom - f.top) / 4;
  for (int y = f.top + 2; y < f.top + qh; ++y)
    for (int x = f.left + 2; x < f.left + qw; ++x) EXPECT_FALSE(dark(img.at(x, y))) << x << "," << y;
  for (int y = f.bottom - qh; y < f.bottom - 1; ++y)
    for (int x = f.right - qw; x < f.right - 1; ++x) EXPECT_FALSE(dark(img.at(x, y))) << x << "," << y;
  // The labels and ticks are outside the frame: something is drawn left of it and below it.
  int left_ink = 0, below_ink = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < f.left - 5; ++x) left_ink += img.at(x, y) == kWhite ? 0 : 1;
  for (int y = f.bottom + 5; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) below_ink += img.at(x, y) == kWhite ? 0 : 1;
  EXPECT_GT(left_ink, 50);
  EXPECT_GT(below_ink, 50);
}

TEST(PlotAxes, ScatterAndDashedSeriesDrawInTheirColors) {
  const Rgb red{220, 0, 0}, blue{0, 0, 220};
  Axes axes;
  axes.series = {Series{"points", {0, 1, 2, 3}, {3, 1, 2, 0}, red, Series::Style::Points},
                 Series{"dashed", {0, 3}, {0, 3}, blue, Series::Style::DashedLine, 2.0}};
  const Image img = plot(axes, 320, 240);
  int reds = 0, blues = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      reds += img.at(x, y) == red ? 1 : 0;
      blues += img.at(x, y) == blue ? 1 : 0;
    }
  EXPECT_GT(reds, 4 * 5);  // four discs (and a legend marker)
  EXPECT_GT(blues, 50);
}

TEST(PlotAxes, DegenerateInputsDrawWithoutCrashing) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  std::vector<Axes> cases;
  auto add = [&](std::vector<double> x, std::vector<double> y, Series::Style style = Series::Style::Line) {
    Axes a;
    a.title = "degenerate";
    a.x_label = "x";
    a.y_label = "y";
    a.series = {Series{"s", std::move(x), std::move(y), palette(0), style}};
    cases.push_back(a);
  };
  add({}, {});
  add({1.0}, {2.0});
  add({1.0}, {2.0}, Series::Style::Points);
  add({0, 1, 2, 3}, {5, 5, 5, 5});
  add({2, 2, 2}, {1, 2, 3}, Series::Style::DashedLine);
  add({0, 1, 2, 3, 4}, {1, nan, 3, inf, -inf});
  add({nan, nan}, {nan, nan});
  add({inf, -inf}, {1, 2});
  add({0, 1, 2}, {0, 1e308, -1e308});
  add({-1e308, 1e308}, {-1e308, 1e308});
  add({0, 1e-300, 2e-300}, {1e-300, 0, 3e-300});
  add({1e15, 1e15 + 1, 1e15 + 2}, {0.001, 0.002, 0.003});
  add({0, 1, 2}, {1, 2});  // mismatched lengths
  Axes no_series;
  cases.push_back(no_series);
  Axes fixed;
  fixed.series = {Series{"", {0, 1}, {0, 1}, kBlack}};
  fixed.x_range = std::pair{3.0, 3.0};
  fixed.y_range = std::pair{nan, 1.0};
  cases.push_back(fixed);
  Axes reversed = fixed;
  reversed.x_range = std::pair{1.0, 0.0};
  reversed.y_range = std::pair{-inf, inf};
  cases.push_back(reversed);
  Axes wide;
  wide.series = {Series{"thick", {0, 1, 2}, {0, 1, 0}, kBlack, Series::Style::DashedLine, 1e9},
                 Series{"thin", {0, 1, 2}, {1, 0, 1}, kBlack, Series::Style::Line, nan}};
  cases.push_back(wide);
  Axes long_text;
  long_text.title = std::string(500, 'W');
  long_text.x_label = std::string(300, 'x') + "\xFF\xFE";
  long_text.y_label = std::string(300, 'y');
  for (int i = 0; i < 40; ++i) long_text.series.push_back(Series{"series " + std::to_string(i), {0, 1}, {0, 1.0 * i}, palette(i)});
  cases.push_back(long_text);

  for (std::size_t i = 0; i < cases.size(); ++i)
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{640, 480}, {120, 90}, {30, 20}, {1, 1}, {0, -5}}) {
      const Image img = plot(cases[i], w, h);
      EXPECT_EQ(img.width, std::max(1, w)) << i;
      EXPECT_EQ(img.height, std::max(1, h)) << i;
      EXPECT_EQ(img.rgb.size(), static_cast<std::size_t>(img.width) * img.height * 3) << i;
      if (w >= 120) {
        EXPECT_GT(count_not(img, kWhite), 100) << "case " << i << " drew no axes";
      }
    }

  EXPECT_EQ(plot_grid({}, 0, 100, 80).width, 100);
  const Image grid = plot_grid(cases, 5, 200, 150, "all the degenerate cases");
  EXPECT_EQ(grid.width, 1000);
  EXPECT_GT(grid.height, 4 * 150);
  EXPECT_EQ(plot_grid(cases, -3, -1, 0, "x").width, 1);

  Bars empty;
  EXPECT_EQ(bar_chart(empty, 200, 100).width, 200);
  Bars odd;
  odd.title = "odd bars";
  odd.categories = {"a", "b", "c", "d", "e"};
  odd.values = {nan, -2, inf, 0, 3};
  odd.annotations = {"nan", "-2", "inf", "0", "3", "extra"};
  for (const auto& ymax : std::vector<std::optional<double>>{std::nullopt, 1.0, -5.0, nan, 0.0})
    for (int w : {640, 50, 1}) {
      odd.y_max = ymax;
      EXPECT_EQ(bar_chart(odd, w, w * 3 / 4 + 1).width, w);
    }
  Bars all_negative;
  all_negative.values = {-1, -3};
  all_negative.categories = {"a"};
  EXPECT_EQ(bar_chart(all_negative, 300, 200).height, 200);

  const std::vector<std::pair<std::string, std::vector<double>>> groups = {
      {"empty", {}}, {"bad", {nan, inf, -inf}}, {"same", {2, 2, 2}}, {"mixed", {-1, 0, 1e-9, 5, nan, 1e300}}};
  for (bool log_x : {false, true})
    for (int bins : {0, 1, 7, 100000})
      for (auto layout : {HistogramLayout::Overlay, HistogramLayout::SideBySide}) {
        EXPECT_EQ(histogram("h", "x", groups, bins, 320, 240, log_x, layout).width, 320);
        EXPECT_EQ(histogram("", "", {}, bins, 64, 48, log_x, layout).width, 64);
        EXPECT_EQ(histogram("h", "x", {{"one", {3.0}}}, bins, 320, 240, log_x, layout).width, 320);
      }
}

TEST(PlotAxes, OutputIsByteIdenticalAcrossCalls) {
  Axes axes;
  axes.title = "Joint 1";
  axes.x_label = "time [s]";
  axes.y_label = "q [rad]";
  Series a{"desired", {}, {}, palette(0), Series::Style::DashedLine};
  Series b{"actual", {}, {}, palette(1)};
  for (int i = 0; i <= 150; ++i) {
    a.x.push_back(i * 0.01);
    a.y.push_back(std::sin(i * 0.03));
    b.x.push_back(i * 0.01);
    b.y.push_back(std::sin(i * 0.03 - 0.1));
  }
  axes.series = {a, b};
  EXPECT_EQ(encode_png(plot(axes, 640, 480)), encode_png(plot(axes, 640, 480)));
  EXPECT_EQ(plot_grid({axes, axes, axes}, 2, 300, 200, "grid").rgb, plot_grid({axes, axes, axes}, 2, 300, 200, "grid").rgb);

  Bars bars;
  bars.categories = {"slow", "medium", "fast"};
  bars.values = {0.9, 0.7, 0.2};
  bars.annotations = {"9/10", "7/10", "2/10"};
  EXPECT_EQ(encode_png(bar_chart(bars, 640, 480)), encode_png(bar_chart(bars, 640, 480)));

  std::vector<double> times;
  for (int i = 1; i <= 200; ++i) times.push_back(std::exp(std::sin(i * 1.7) * 3.0));
  const auto h1 = histogram("t", "ms", {{"a", times}}, 30, 640, 480, true);
  const auto h2 = histogram("t", "ms", {{"a", times}}, 30, 640, 480, true);
  EXPECT_EQ(h1.rgb, h2.rgb);
}

TEST(PlotBars, BarHeightsAreOrderedLikeTheValues) {
  const Rgb bar{200, 30, 30};
  Bars bars;
  bars.title = "bars";
  bars.y_label = "value";
  bars.categories = {"a", "b", "c", "d", "e"};
  bars.values = {3.0, 1.0, 4.0, 2.0, 0.5};
  bars.color = bar;
  const Image img = bar_chart(bars, 500, 400);
  // The bars' columns: runs of bar-colored pixels along a row just above the baseline.
  int base_row = -1;
  for (int y = img.height - 1; y >= 0 && base_row < 0; --y)
    for (int x = 0; x < img.width; ++x)
      if (img.at(x, y) == bar) {
        base_row = y;
        break;
      }
  ASSERT_GE(base_row, 0);
  std::vector<int> centers;
  for (int x = 0; x < img.width;) {
    if (!(img.at(x, base_row) == bar)) {
      ++x;
      continue;
    }
    const int start = x;
    while (x < img.width && img.at(x, base_row) == bar) ++x;
    centers.push_back((start + x - 1) / 2);
  }
  ASSERT_EQ(centers.size(), bars.values.size());
  std::vector<int> heights;
  for (int cx : centers) {
    int h = 0;
    for (int y = 0; y < img.height; ++y) h += img.at(cx, y) == bar ? 1 : 0;
    heights.push_back(h);
  }
  for (std::size_t i = 0; i < heights.size(); ++i)
    for (std::size_t j = 0; j < heights.size(); ++j)
      if (bars.values[i] < bars.values[j]) {
        EXPECT_LT(heights[i], heights[j]) << i << " vs " << j;
      }
  // And roughly proportional: 4.0 is eight times 0.5.
  EXPECT_NEAR(static_cast<double>(heights[2]) / heights[4], 8.0, 0.5);
}

TEST(PlotHistogram, CountsLandInTheirBins) {
  // 10 values in the lower half and 30 in the upper: the right half has more ink of the group color.
  std::vector<double> v;
  for (int i = 0; i < 10; ++i) v.push_back(0.1 + 0.03 * i);
  for (int i = 0; i < 30; ++i) v.push_back(0.6 + 0.01 * i);
  v.push_back(0.0);
  v.push_back(1.0);
  const Image img = histogram("", "", {{"g", v}}, 2, 400, 300, false, HistogramLayout::SideBySide);
  const Rgb c = palette(0);
  const Frame f = find_frame(img);
  int left = 0, right = 0;
  for (int y = f.top; y <= f.bottom; ++y)
    for (int x = f.left; x <= f.right; ++x)
      if (img.at(x, y) == c) (x < (f.left + f.right) / 2 ? left : right) += 1;
  EXPECT_GT(left, 0);
  EXPECT_NEAR(static_cast<double>(right) / left, 31.0 / 11.0, 0.2);
}

TEST(PlotPalette, WrapsAndDiffers) {
  EXPECT_EQ(palette(0), palette(8));
  EXPECT_EQ(palette(-1), palette(7));
  std::set<std::tuple<int, int, int>> colors;
  for (int i = 0; i < 8; ++i) colors.insert({palette(i).r, palette(i).g, palette(i).b});
  EXPECT_EQ(colors.size(), 8u);
}

/// One sample of each kind, for looking at; run explicitly (see the top of the file).
TEST(PlotSamples, DISABLED_WriteSamples) {
  const std::string dir = "/tmp/plot_samples";
  std::filesystem::create_directories(dir);
  // Joint tracking like the paper's Fig. 6: desired (dashed) and actual (solid) over 0..1.5 s.
  const char* names[8] = {"base x", "base y", "shoulder pan", "shoulder lift", "elbow", "wrist 1", "wrist 2", "wrist 3"};
  const char* units[8] = {"x [m]", "y [m]", "q1 [rad]", "q2 [rad]", "q3 [rad]", "q4 [rad]", "q5 [rad]", "q6 [rad]"};
  const double q0[8] = {0, 0, 0.1, -1.6, 1.4, -1.2, -1.57, 0}, q1[8] = {0.45, -0.2, 0.9, -1.1, 0.6, -0.9, -1.2, 0.8};
  auto min_jerk = [](double t) {
    const double s = std::clamp(t / 0.9, 0.0, 1.0);
    return s * s * s * (10 - 15 * s + 6 * s * s);
  };
  std::vector<Axes> panels;
  for (int j = 0; j < 8; ++j) {
    Axes a;
    a.title = names[j];
    a.x_label = "time [s]";
    a.y_label = units[j];
    Series desired{"desired", {}, {}, palette(0), Series::Style::DashedLine};
    Series actual{"actual", {}, {}, palette(1)};
    for (int i = 0; i <= 150; ++i) {
      const double t = i * 0.01, settle = std::max(0.0, t - 0.9), d = q1[j] - q0[j];
      desired.x.push_back(t);
      desired.y.push_back(q0[j] + d * min_jerk(t));
      actual.x.push_back(t);
      actual.y.push_back(q0[j] + d * min_jerk(t - 0.06) + 0.06 * d * std::exp(-6 * settle) * std::sin(12 * settle));
    }
    a.series = {desired, actual};
    a.x_range = std::pair{0.0, 1.5};
    a.legend = j == 0;
    panels.push_back(a);
  }
  write_png(plot_grid(panels, 4, 160, 226, "Joint tracking, nominal throw"), dir + "/joint_tracking_grid.png");
  write_png(plot_grid(panels, 4, 320, 300, "Joint tracking, nominal throw"), dir + "/joint_tracking_grid_large.png");

  Bars b;
  b.title = "Success rate by throw speed";
  b.x_label = "throw speed [m/s]";
  b.y_label = "success rate";
  b.categories = {"4-5", "5-6", "6-7", "7-8", "8-9", "9-10"};
  const int caught[6] = {14, 13, 12, 9, 5, 1}, total[6] = {14, 14, 14, 13, 12, 10};
  for (int i = 0; i < 6; ++i) {
    b.values.push_back(static_cast<double>(caught[i]) / total[i]);
    b.annotations.push_back(std::to_string(caught[i]) + "/" + std::to_string(total[i]));
  }
  b.y_max = 1.0;
  write_png(bar_chart(b, 640, 480), dir + "/success_by_speed.png");

  // Deterministic stand-ins for two planners' compute times (an R2 low-discrepancy sequence).
  std::vector<double> ds, sqp;
  for (int i = 0; i < 300; ++i) {
    const double u = std::fmod(0.5 + i * 0.7548776662, 1.0), v = std::fmod(0.5 + i * 0.5698402910, 1.0);
    ds.push_back(0.08 * std::exp(1.2 * (u + v - 1.0)));
    sqp.push_back(4.0 * std::exp(1.5 * (u + v - 1.0)) + 0.5 * u);
  }
  write_png(histogram("Plan compute time", "compute time [ms]", {{"ds", ds}, {"sqp", sqp}}, 40, 640, 480, true),
            dir + "/compute_time_hist.png");
  write_png(histogram("Plan compute time", "compute time [ms]", {{"ds", ds}, {"sqp", sqp}}, 20, 640, 480, false,
                      HistogramLayout::SideBySide),
            dir + "/compute_time_hist_side_by_side.png");

  Axes sc;
  sc.title = "Ball arrival points";
  sc.x_label = "arrival x [m]";
  sc.y_label = "arrival y [m]";
  Series ok{"caught", {}, {}, palette(2), Series::Style::Points};
  Series miss{"missed", {}, {}, palette(1), Series::Style::Points};
  for (int i = 0; i < 200; ++i) {
    const double u = std::fmod(0.5 + i * 0.7548776662, 1.0), v = std::fmod(0.5 + i * 0.5698402910, 1.0);
    const double x = 0.6 + 0.9 * (u + v) / 2 + 0.3 * (u - 0.5), y = -0.5 + v;
    Series& s = std::hypot(x - 1.0, y * 1.3) < 0.3 ? ok : miss;
    s.x.push_back(x);
    s.y.push_back(y);
  }
  sc.series = {ok, miss};
  write_png(plot(sc, 640, 480), dir + "/arrival_scatter.png");

  Image font(560, 130);
  draw_text(font, 8, 8, "ABCDEFGHIJKLMNOPQRSTUVWXYZ 0123456789", kBlack, 2);
  draw_text(font, 8, 34, "abcdefghijklmnopqrstuvwxyz .,-+:%/()[]_=<>'", kBlack, 2);
  draw_text(font, 8, 60, "!\"#$&*;?@\\^`{|}~ 90\xC2\xB0 \xC2\xB1" "5 \xC2\xB5s", kBlack, 2);
  draw_text(font, 8, 88, "The quick brown fox jumps over the lazy dog: q1 = 0.25 rad, 12/14 (86%)", kBlack);
  draw_text(font, 8, 104, "x\xC2\xB2 \xE2\x82\xAC (no glyph: box)", kBlack);
  draw_text(font, 548, 122, "vertical", {200, 0, 0}, 1, -1, true);
  write_png(font, dir + "/font.png");
}

}  // namespace
}  // namespace catchsim
