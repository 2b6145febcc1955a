// Line plots as PNG files (PLplot, cairo driver): the figures of terra/plot/figure.hpp, drawn.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "terra/plot/figure.hpp"

namespace terra::plot {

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
