// What a figure holds, for the library to build and src/plot to draw (PLplot): stacked panels of
// lines, markers, bars and arrows sharing the x axis. Header-only, no drawing here.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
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

/// A series of (x, y) in the plot's units: x_scale x and y_scale y of the given values.
inline auto series(std::string label, const std::vector<double>& x, const std::vector<double>& y, double x_scale = 1.0,
                   double y_scale = 1.0, bool points = false) -> Series {
  Series s{std::move(label), {}, {}, points};
  s.x.reserve(x.size());
  s.y.reserve(y.size());
  for (std::size_t k = 0; k < x.size() && k < y.size(); ++k) {
    s.x.push_back(x_scale * x[k]);
    s.y.push_back(y_scale * y[k]);
  }
  return s;
}

}  // namespace terra::plot
