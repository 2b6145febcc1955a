// Line plots as PNG files (PLplot, cairo driver): stacked panels sharing the x axis.
#pragma once

#include <string>
#include <vector>

namespace terra::plot {

/// One line: a label for the legend, and its points (a NaN breaks the line: one series, many paths).
struct Series {
  std::string label;
  std::vector<double> x, y;
  bool points = false;  ///< draw markers instead of a line (measurements)
  bool bars = false;    ///< draw bars from 0 (categorical figures); bar_offset shifts them along x
  double bar_offset = 0.0;
  double bar_width = 0.35;
  int colour = -1;      ///< palette index; -1: by position in the panel
  int line_style = 1;   ///< PLplot line style: 1 solid, 2 short dashes, 3 long dashes
  double marker_scale = 1.0;  ///< size of the markers of a points series (1: the default)
  /// Arrows (a quiver plot) when u and v are set: from (x, y) to (x + u, y + v), data units.
  std::vector<double> u{};
  std::vector<double> v{};
};

/// One panel: its y-axis label and lines.
struct Panel {
  std::string ylabel;
  std::vector<Series> series;
};

/// A figure: panels stacked top to bottom.
struct Figure {
  std::string title;
  std::string xlabel;
  std::vector<Panel> panels;
  std::vector<std::string> xticks;  ///< categorical x axis: label k at x = k (numeric axis when empty)
  double legend_width = 0.24;  ///< fraction of the width kept right of the plots for the legend
  bool equal_aspect = false;  ///< one unit of x as long as one unit of y (side views); widens a range to fit
  int width_px = 900;
  int height_px_per_panel = 300;
};

/// Write the figure as PNG, atomically (temporary file, then rename). Throws terra::error(io).
void write_png(const Figure& fig, const std::string& path);

}  // namespace terra::plot
