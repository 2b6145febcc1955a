// Line plots as PNG files (PLplot, cairo driver): stacked panels sharing the x axis.
#pragma once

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

/// A measured curve (markers) and the law fitted to it (a line) on `panel`, both in one colour,
/// their coordinates multiplied by x_scale and y_scale (SI to the plot's units, e.g. m → mm).
inline void add_measured_and_fit(Panel& panel, int colour, std::string label, const std::vector<double>& x,
                                 const std::vector<double>& y, std::string fit_label, const std::vector<double>& fit_x,
                                 const std::vector<double>& fit_y, double x_scale, double y_scale) {
  Series d{std::move(label), {}, {}, true};
  d.colour = colour;
  d.marker_scale = 0.6;
  for (std::size_t k = 0; k < x.size(); ++k) {
    d.x.push_back(x_scale * x[k]);
    d.y.push_back(y_scale * y[k]);
  }
  Series f{std::move(fit_label), {}, {}};
  f.colour = colour;
  for (std::size_t k = 0; k < fit_x.size(); ++k) {
    f.x.push_back(x_scale * fit_x[k]);
    f.y.push_back(y_scale * fit_y[k]);
  }
  panel.series.push_back(std::move(d));
  panel.series.push_back(std::move(f));
}

/// Write the figure as PNG, atomically (temporary file, then rename). Throws terra::error(io).
void write_png(const Figure& fig, const std::string& path);

/// A bevameter's figure (the DEM's virtual one and real data): the plates' pressure–sinkage
/// panel above the shear boxes' stress–displacement panel, both against mm.
inline void write_bevameter_png(std::string title, Panel plates, Panel shears, const std::string& path) {
  Figure fig;
  fig.title = std::move(title);
  fig.xlabel = "sinkage z (top), shear displacement j (bottom) [mm]";
  fig.panels = {std::move(plates), std::move(shears)};
  fig.width_px = 1200;
  fig.height_px_per_panel = 420;
  fig.legend_width = 0.22;
  write_png(fig, path);
}

}  // namespace terra::plot
