// report/plot.h: line charts written as PNG, drawn with OpenImageIO (lines, boxes, text).
//
//   report::PlotPanel speed{"View angular speed", "deg/s", {{"focus", times, speeds}}};
//   report::write_plot("out/plot.png", {speed, roll});   // throws renderer::Error
//
// Panels are stacked top to bottom and share the x range (the union of all series' x). Each
// panel has a frame, "nice" ticks (1, 2 or 5 x 10^k) with grid lines and numbers on both axes,
// its title and y label on top, and a legend on the right with one colour per series (the same
// colour for a series index in every panel). The y range covers the finite values and 0; when
// a few spikes would flatten everything else (max > 2 x the 99th percentile of the values in the
// panel), the axis stops at 1.2 x that percentile, lines are clipped at the frame and the title
// says "(axis clipped at V)". Non-finite y values leave a gap in the line. Labels need the font
// of label_font() (contact_sheet.h); without it the plot is written without text.
#pragma once

#include <glm/vec3.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace report {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;  // parallel; non-finite y: a gap
};

struct PlotPanel {
  std::string title;
  std::string y_label;  // unit or quantity, printed above the y axis
  std::vector<PlotSeries> series;
};

struct PlotStyle {
  int width = 960;          // pixels, >= 320
  int panel_height = 300;   // pixels per panel, >= 120
  std::string x_label = "time (s)";
};

// Writes the panels as an sRGB 8-bit PNG (atomic). Throws renderer::Error when there are no
// panels, the path is not .png, a series' x and y differ in length, or the write fails.
void write_plot(const std::filesystem::path& path, const std::vector<PlotPanel>& panels, const PlotStyle& style = {});

// Colour of series i (sRGB in [0, 1]); a palette of 8 distinct colours, cycling.
glm::vec3 plot_colour(int i);

// Tick values inside [lo, hi], spaced by 1, 2 or 5 x 10^k, about `target` (>= 2) of them; empty
// when lo >= hi or either is not finite.
std::vector<double> nice_ticks(double lo, double hi, int target);

}  // namespace report
