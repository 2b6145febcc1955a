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

/// A measured curve (markers) and the law fitted to it (a line) on `panel`, both in one colour,
/// their coordinates multiplied by x_scale and y_scale (SI to the plot's units, e.g. m → mm).
inline void add_measured_and_fit(Panel& panel, int colour, std::string label, const std::vector<double>& x,
                                 const std::vector<double>& y, std::string fit_label, const std::vector<double>& fit_x,
                                 const std::vector<double>& fit_y, double x_scale, double y_scale) {
  Series d = series(std::move(label), x, y, x_scale, y_scale, true);
  d.colour = colour;
  d.marker_scale = 0.6;
  Series f = series(std::move(fit_label), fit_x, fit_y, x_scale, y_scale);
  f.colour = colour;
  panel.series.push_back(std::move(d));
  panel.series.push_back(std::move(f));
}

/// A bevameter's figure (the DEM's virtual one and real data): the plates' pressure–sinkage
/// panel above the shear boxes' stress–displacement panel, both against mm.
inline auto bevameter_figure(std::string title, Panel plates, Panel shears) -> Figure {
  Figure fig;
  fig.title = std::move(title);
  fig.xlabel = "sinkage z (top), shear displacement j (bottom) [mm]";
  fig.panels = {std::move(plates), std::move(shears)};
  fig.width_px = 1200;
  fig.height_px_per_panel = 420;
  fig.legend_width = 0.22;
  return fig;
}

/// A figure and the file it is written to.
struct NamedFigure {
  std::string file;
  Figure figure;
};

}  // namespace terra::plot
