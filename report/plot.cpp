#include "report/plot.h"

#include "renderer/atomic_file.h"
#include "report/contact_sheet.h"
#include "renderer/error.h"
#include "portable/math.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace report {

using renderer::Error;
using renderer::Image;
using renderer::write_atomically;
namespace {

constexpr int kLeft = 72, kRight = 200, kTop = 34, kBottom = 44;  // margins of a panel's plot area
constexpr int kFont = 13;

std::string format_tick(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6);
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::abs(v) < 1e-12 * step ? 0.0 : v);
  return buf;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(std::floor(p * static_cast<double>(v.size() - 1))));
  return v[i];
}

}  // namespace

glm::vec3 plot_colour(int i) {
  static const glm::vec3 kPalette[8] = {{0.12f, 0.47f, 0.71f}, {1.00f, 0.50f, 0.05f}, {0.17f, 0.63f, 0.17f},
                                        {0.84f, 0.15f, 0.16f}, {0.58f, 0.40f, 0.74f}, {0.55f, 0.34f, 0.29f},
                                        {0.89f, 0.47f, 0.76f}, {0.50f, 0.50f, 0.50f}};
  return kPalette[((i % 8) + 8) % 8];
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) return out;
  const double raw = (hi - lo) / std::max(target, 2);
  const double mag = portable::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * mag;
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) out.push_back(k * step);
  return out;
}

namespace {

using OIIO::ImageBufAlgo::TextAlignX;
using OIIO::ImageBufAlgo::TextAlignY;

constexpr float kWhite[3] = {1.0f, 1.0f, 1.0f}, kBlack[3] = {0.0f, 0.0f, 0.0f}, kGrid[3] = {0.88f, 0.88f, 0.88f};

// One panel's plot area (pixels), its data ranges, and its title; maps data to pixels.
struct PanelFrame {
  int ax0{}, ax1{}, ay0{}, ay1{};
  double x0{}, x1{}, y0{}, y1{};
  std::string title{};

  double px(double x) const { return ax0 + (x - x0) / (x1 - x0) * (ax1 - ax0); }
  double py(double y) const { return ay1 - (y - y0) / (y1 - y0) * (ay1 - ay0); }
};

void check_request(const std::filesystem::path& path, const std::vector<PlotPanel>& panels) {
  if (panels.empty()) throw Error(path.string() + ": plot has no panels");
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".png") throw Error(path.string() + ": a plot must be .png");
}

// The x range all panels share: the finite x of every series ([x0, x0 + 1] when empty or a point).
std::pair<double, double> shared_x_range(const std::filesystem::path& path, const std::vector<PlotPanel>& panels) {
  double x0 = INFINITY, x1 = -INFINITY;
  for (const PlotPanel& p : panels) {
    for (const PlotSeries& s : p.series) {
      if (s.x.size() != s.y.size()) throw Error(path.string() + ": series '" + s.name + "' has x and y of different lengths");
      for (double x : s.x) {
        if (std::isfinite(x)) x0 = std::min(x0, x), x1 = std::max(x1, x);
      }
    }
  }
  if (!(x0 < x1)) x0 = std::isfinite(x0) ? x0 : 0.0, x1 = x0 + 1.0;
  return {x0, x1};
}

// The y range of panel p: its finite values and 0, clipped at spikes (noted in the title), padded.
void fit_y_range(const PlotPanel& p, PanelFrame& f) {
  std::vector<double> values;
  for (const PlotSeries& s : p.series) {
    for (double y : s.y) {
      if (std::isfinite(y)) values.push_back(y);
    }
  }
  double y0 = 0.0, y1 = 0.0;
  for (double v : values) y0 = std::min(y0, v), y1 = std::max(y1, v);
  f.title = p.title;
  const double top = percentile(values, 0.99);
  if (top > 0.0 && y1 > 2.0 * top) {
    y1 = 1.2 * top;
    char buf[64];
    std::snprintf(buf, sizeof buf, "  (axis clipped at %.4g)", y1);
    f.title += buf;
  }
  const double bottom = percentile(values, 0.01);
  if (bottom < 0.0 && y0 < 2.0 * bottom) y0 = 1.2 * bottom;
  if (!(y1 > y0)) y1 = y0 + 1.0;
  const double pad = 0.05 * (y1 - y0);
  y1 += pad;
  if (y0 < 0.0) y0 -= pad;
  f.y0 = y0;
  f.y1 = y1;
}

// Panel pi (of height ph) of a plot `width` wide, with the shared x range.
PanelFrame panel_frame(const PlotPanel& p, int pi, int width, int ph, double x0, double x1) {
  PanelFrame f{.ax0 = kLeft, .ax1 = width - kRight, .ay0 = pi * ph + kTop, .ay1 = (pi + 1) * ph - kBottom, .x0 = x0, .x1 = x1};
  fit_y_range(p, f);
  return f;
}

// Grid and ticks (their numbers only with a font), and the zero line.
void draw_grid(OIIO::ImageBuf& img, const PanelFrame& f, const std::string& font) {
  const bool text = !font.empty();
  const std::vector<double> xt = nice_ticks(f.x0, f.x1, 10), yt = nice_ticks(f.y0, f.y1, 6);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double x : xt) {
    const int X = static_cast<int>(std::lround(f.px(x)));
    OIIO::ImageBufAlgo::render_line(img, X, f.ay0, X, f.ay1, kGrid);
    OIIO::ImageBufAlgo::render_line(img, X, f.ay1, X, f.ay1 + 4, kBlack);
    if (text) {
      OIIO::ImageBufAlgo::render_text(img, X, f.ay1 + 6, format_tick(x, xstep), kFont, font, kBlack, TextAlignX::Center,
                                      TextAlignY::Top);
    }
  }
  for (double y : yt) {
    const int Y = static_cast<int>(std::lround(f.py(y)));
    OIIO::ImageBufAlgo::render_line(img, f.ax0, Y, f.ax1, Y, kGrid);
    OIIO::ImageBufAlgo::render_line(img, f.ax0 - 4, Y, f.ax0, Y, kBlack);
    if (text) {
      OIIO::ImageBufAlgo::render_text(img, f.ax0 - 7, Y, format_tick(y, ystep), kFont, font, kBlack, TextAlignX::Right,
                                      TextAlignY::Center);
    }
  }
  if (f.y0 < 0.0 && f.y1 > 0.0) {  // the zero line
    const int Y = static_cast<int>(std::lround(f.py(0.0)));
    const float zero[3] = {0.6f, 0.6f, 0.6f};
    OIIO::ImageBufAlgo::render_line(img, f.ax0, Y, f.ax1, Y, zero);
  }
}

// Lines, clipped to the frame, 2 pixels thick.
void draw_series(OIIO::ImageBuf& img, const PanelFrame& f, const PlotPanel& p) {
  const OIIO::ROI clip(f.ax0, f.ax1 + 1, f.ay0, f.ay1 + 1, 0, 1, 0, 3);
  for (std::size_t si = 0; si < p.series.size(); ++si) {
    const PlotSeries& s = p.series[si];
    const glm::vec3 c = plot_colour(static_cast<int>(si));
    const float col[3] = {c.r, c.g, c.b};
    bool have_prev = false;
    int prev_x = 0, prev_y = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        have_prev = false;
        continue;
      }
      const double yc = std::clamp(f.py(s.y[i]), f.ay0 - 2.0, f.ay1 + 2.0);
      const int X = static_cast<int>(std::lround(f.px(s.x[i]))), Y = static_cast<int>(std::lround(yc));
      if (have_prev) {
        OIIO::ImageBufAlgo::render_line(img, prev_x, prev_y, X, Y, col, false, clip);
        OIIO::ImageBufAlgo::render_line(img, prev_x, prev_y + 1, X, Y + 1, col, false, clip);
      }
      have_prev = true;
      prev_x = X;
      prev_y = Y;
    }
  }
}

// The title, the y label above the axis and the x label below it (with the font only).
void draw_labels(OIIO::ImageBuf& img, const PanelFrame& f, const PlotPanel& p, const PlotStyle& style, const std::string& font) {
  if (font.empty()) return;
  OIIO::ImageBufAlgo::render_text(img, f.ax0, f.ay0 - 8, f.title, kFont + 2, font, kBlack);
  OIIO::ImageBufAlgo::render_text(img, 8, f.ay0 - 8, p.y_label, kFont, font, kBlack);
  OIIO::ImageBufAlgo::render_text(img, (f.ax0 + f.ax1) / 2, f.ay1 + 24, style.x_label, kFont, font, kBlack,
                                  TextAlignX::Center, TextAlignY::Top);
}

// Legend: a colour swatch and the name per series.
void draw_legend(OIIO::ImageBuf& img, const PanelFrame& f, const PlotPanel& p, const std::string& font) {
  for (std::size_t si = 0; si < p.series.size(); ++si) {
    const glm::vec3 c = plot_colour(static_cast<int>(si));
    const float col[3] = {c.r, c.g, c.b};
    const int ly = f.ay0 + 8 + static_cast<int>(si) * (kFont + 8);
    OIIO::ImageBufAlgo::render_box(img, f.ax1 + 14, ly, f.ax1 + 34, ly + 4, col, true);
    if (!font.empty()) {
      OIIO::ImageBufAlgo::render_text(img, f.ax1 + 40, ly + 2, p.series[si].name, kFont, font, kBlack, TextAlignX::Left,
                                      TextAlignY::Center);
    }
  }
}

void draw_panel(OIIO::ImageBuf& img, const PanelFrame& f, const PlotPanel& p, const PlotStyle& style, const std::string& font) {
  draw_grid(img, f, font);
  draw_series(img, f, p);
  OIIO::ImageBufAlgo::render_box(img, f.ax0, f.ay0, f.ax1, f.ay1, kBlack);
  draw_labels(img, f, p, style, font);
  draw_legend(img, f, p, font);
}

}  // namespace

void write_plot(const std::filesystem::path& path, const std::vector<PlotPanel>& panels, const PlotStyle& style) {
  check_request(path, panels);
  const int width = std::max(style.width, 320), ph = std::max(style.panel_height, 120);
  const int n = static_cast<int>(panels.size());
  OIIO::ImageBuf img(OIIO::ImageSpec(width, ph * n, 3, OIIO::TypeDesc::FLOAT));
  OIIO::ImageBufAlgo::fill(img, kWhite);
  const std::filesystem::path font_path = label_font();
  const std::string font = font_path.string();  // empty: no font, no text
  const auto [x0, x1] = shared_x_range(path, panels);
  for (int pi = 0; pi < n; ++pi) {
    const PlotPanel& p = panels[static_cast<std::size_t>(pi)];
    draw_panel(img, panel_frame(p, pi, width, ph, x0, x1), p, style, font);
  }
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    if (!img.write(tmp.string(), OIIO::TypeDesc::UINT8, "png")) {
      throw Error(path.string() + ": cannot write plot: " + img.geterror());
    }
  });
}

}  // namespace report
