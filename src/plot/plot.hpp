// Line plots as PNG files (PLplot, cairo driver): the figures of terra/plot/figure.hpp, drawn.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "terra/plot/figure.hpp"

namespace terra::plot {

/// Write the figure as PNG, atomically (temporary file, then rename). Throws terra::error(io).
void write_png(const Figure& fig, const std::string& path);

/// Write each figure to its file.
inline void write_pngs(const std::vector<NamedFigure>& figures) {
  for (const NamedFigure& f : figures) write_png(f.figure, f.file);
}

}  // namespace terra::plot
