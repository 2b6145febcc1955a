#include "plot.hpp"

#include <fmt/format.h>
#include <plplot/plplot.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::plot {
namespace {

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  void pad(double frac) {
    if (!(lo <= hi)) {
      lo = 0.0;
      hi = 1.0;
    }
    double span = hi - lo;
    if (span <= 0.0) {  // one value (a sweep of one slip): a window of 10 % of it (at least 0.1) around it
      span = std::max(std::abs(hi), 1.0) * 0.1;
      lo -= 0.5 * span;
      hi += 0.5 * span;
    }
    lo -= frac * span;
    hi += frac * span;
  }
};

// Colour map 0 indices: a palette that reads on white.
constexpr int palette[][3] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189},
                              {255, 127, 14}, {23, 190, 207}, {140, 86, 75}, {127, 127, 127}};
constexpr int palette_size = 8;
constexpr int ink = 9;
constexpr int grid = 10;

}  // namespace

void write_png(const Figure& fig, const std::string& path) {
  const std::string tmp = runtime::temporary_for(path);
  const int np = static_cast<int>(std::max<std::size_t>(fig.panels.size(), 1));

  plsdev("pngcairo");
  plsfnam(tmp.c_str());
  plspage(0, 0, fig.width_px, fig.height_px_per_panel * np, 0, 0);
  plscolbg(255, 255, 255);
  // colour 0 is the background; 1..8 the palette, 9 black (text, axes), 10 the grid
  plscol0(0, 255, 255, 255);
  for (int i = 0; i < palette_size; ++i) plscol0(i + 1, palette[i][0], palette[i][1], palette[i][2]);
  plscol0(ink, 0, 0, 0);
  plscol0(grid, 225, 225, 225);
  plinit();
  plfont(1);
  plschr(0.0, 0.8);

  Range xr;
  for (const Panel& p : fig.panels)
    for (const Series& s : p.series) {
      for (double v : s.x) xr.add(v);
      for (std::size_t i = 0; i < std::min(s.x.size(), s.u.size()); ++i) xr.add(s.x[i] + s.u[i]);
    }
  xr.pad(0.0);
  const bool categorical = !fig.xticks.empty();
  if (categorical) {
    xr.lo = -0.6;
    xr.hi = static_cast<double>(fig.xticks.size()) - 0.4;
  }

  // margins of at least 40 px above (the title) and 60 px below (the x labels), whatever the height
  const double page_px = static_cast<double>(fig.height_px_per_panel) * np;
  const double top = 1.0 - std::max(0.07, 40.0 / page_px);
  const double bottom = std::max(0.08, 60.0 / page_px);
  const double gap = 0.05 / np;
  const double h = (top - bottom - gap * (np - 1)) / np;
  pladv(0);
  for (int k = 0; k < np; ++k) {
    const Panel& p = fig.panels[static_cast<std::size_t>(k)];
    Range yr;
    for (const Series& s : p.series) {
      for (double v : s.y) yr.add(v);
      for (std::size_t i = 0; i < std::min(s.y.size(), s.v.size()); ++i) yr.add(s.y[i] + s.v[i]);
      if (s.bars) yr.add(0.0);
    }
    yr.pad(0.06);
    const double y1 = top - k * (h + gap);
    if (fig.equal_aspect) {
      // Widen whichever range is the tighter so that a unit spans as many pixels in x as in y.
      const double wpx = (1.0 - fig.legend_width - 0.11) * fig.width_px;
      const double hpx = h * fig.height_px_per_panel * np;
      const double sx = (xr.hi - xr.lo) / wpx;
      const double sy = (yr.hi - yr.lo) / hpx;
      if (sx > sy) {
        const double c = 0.5 * (yr.lo + yr.hi);
        yr.lo = c - 0.5 * sx * hpx;
        yr.hi = c + 0.5 * sx * hpx;
      } else {
        const double c = 0.5 * (xr.lo + xr.hi);
        xr.lo = c - 0.5 * sy * wpx;
        xr.hi = c + 0.5 * sy * wpx;
      }
    }
    plvpor(0.11, 1.0 - fig.legend_width, y1 - h, y1);
    plwind(xr.lo, xr.hi, yr.lo, yr.hi);
    plcol0(ink);
    plwidth(1.0);
    const bool last = k == np - 1;
    const char* xopt = categorical ? "bc" : (last ? "bcnst" : "bcst");
    // light grid
    plcol0(grid);
    plbox(categorical ? "" : "g", 0.0, 0, "g", 0.0, 0);
    plcol0(ink);
    plbox(xopt, 0.0, 0, "bcnstv", 0.0, 0);
    if (categorical && last) {
      for (std::size_t t = 0; t < fig.xticks.size(); ++t) {
        const double pos = (static_cast<double>(t) - xr.lo) / (xr.hi - xr.lo);
        plmtex("b", 1.5, pos, 0.5, fig.xticks[t].c_str());
      }
    }
    plmtex("l", 5.0, 0.5, 0.5, p.ylabel.c_str());
    if (last) plmtex("b", 3.2, 0.5, 0.5, fig.xlabel.c_str());
    std::vector<PLINT> opt, lcol, lsty, scol, snum;
    std::vector<PLFLT> lwid, sscale;
    std::vector<const char*> text, symbols;
    for (std::size_t s = 0; s < p.series.size(); ++s) {
      const Series& ser = p.series[s];
      const int col = 1 + (ser.colour >= 0 ? ser.colour % palette_size : static_cast<int>(s % palette_size));
      plcol0(col);
      plwidth(2.0);
      pllsty(ser.line_style);
      std::vector<PLFLT> xs, ys;
      for (std::size_t i = 0; i < std::min(ser.x.size(), ser.y.size()); ++i) {
        if (std::isfinite(ser.x[i]) && std::isfinite(ser.y[i])) {
          xs.push_back(ser.x[i]);
          ys.push_back(ser.y[i]);
        }
      }
      const bool arrows = !ser.u.empty() && ser.u.size() == ser.x.size() && ser.v.size() == ser.y.size();
      if (arrows) {
        // a shaft and a two-stroke head (30 % of the length, ±25°), in data units
        plwidth(1.0);
        for (std::size_t i = 0; i < std::min(ser.x.size(), ser.y.size()); ++i) {
          const double x0 = ser.x[i], y0 = ser.y[i], du = ser.u[i], dv = ser.v[i];
          if (!(std::isfinite(x0) && std::isfinite(y0) && std::isfinite(du) && std::isfinite(dv))) continue;
          if (du == 0.0 && dv == 0.0) continue;
          const double xe = x0 + du, ye = y0 + dv;
          pljoin(x0, y0, xe, ye);
          const double c = std::cos(0.436), sn = std::sin(0.436);
          for (double side : {1.0, -1.0}) {
            const double hx = -0.3 * (c * du - side * sn * dv);
            const double hy = -0.3 * (side * sn * du + c * dv);
            pljoin(xe, ye, xe + hx, ye + hy);
          }
        }
        plwidth(2.0);
      } else if (ser.bars) {
        for (std::size_t i = 0; i < xs.size(); ++i) {
          const double x0 = xs[i] + ser.bar_offset - 0.5 * ser.bar_width;
          const double x1 = x0 + ser.bar_width;
          PLFLT bx[4] = {x0, x0, x1, x1};
          PLFLT by[4] = {0.0, ys[i], ys[i], 0.0};
          plfill(4, bx, by);
        }
      } else if (ser.points) {
        plssym(0.0, ser.marker_scale);
        plpoin(static_cast<PLINT>(xs.size()), xs.data(), ys.data(), 4);
        plssym(0.0, 1.0);
      } else {
        // a line, broken where a point is not finite (NaN separates the paths of one series)
        std::vector<PLFLT> rx, ry;
        auto flush = [&] {
          if (rx.size() > 1) plline(static_cast<PLINT>(rx.size()), rx.data(), ry.data());
          rx.clear();
          ry.clear();
        };
        for (std::size_t i = 0; i < std::min(ser.x.size(), ser.y.size()); ++i) {
          if (std::isfinite(ser.x[i]) && std::isfinite(ser.y[i])) {
            rx.push_back(ser.x[i]);
            ry.push_back(ser.y[i]);
          } else {
            flush();
          }
        }
        flush();
      }
      pllsty(1);
      opt.push_back(ser.bars ? PL_LEGEND_COLOR_BOX : ser.points ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE);
      lcol.push_back(col);
      lsty.push_back(ser.line_style);
      lwid.push_back(2.0);
      scol.push_back(col);
      snum.push_back(1);
      sscale.push_back(1.0);
      text.push_back(ser.label.c_str());
      symbols.push_back("o");
    }
    if (!p.series.empty() && (k == 0 || p.series.size() != fig.panels[0].series.size())) {
      std::vector<PLINT> tcol(p.series.size(), ink);
      std::vector<PLINT> bpat(p.series.size(), 0);
      std::vector<PLFLT> bscale(p.series.size(), 0.8);
      PLFLT lw = 0.0;
      PLFLT lh = 0.0;
      plcol0(ink);
      plwidth(1.0);
      pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE,
               0.02, 0.0, 0.08, 0, 0, 1, 0, 0, static_cast<PLINT>(p.series.size()), opt.data(), 0.8, 0.75, 1.5, 0.0,
               tcol.data(), text.data(), lcol.data(), bpat.data(), bscale.data(), lwid.data(), lcol.data(), lsty.data(), lwid.data(),
               scol.data(), sscale.data(), snum.data(), symbols.data());
    }
  }
  // The title over the whole page (a long one is not cut off by the legend's margin).
  plvpor(0.02, 0.98, top, top + 0.01);
  plwind(0.0, 1.0, 0.0, 1.0);
  plcol0(ink);
  {  // a title wider than the page is set smaller until it fits (never cut at the edges); PLplot
     // 5.15 has no string-length query, so the width is estimated at 0.6 character heights a glyph
    PLFLT x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0, def = 0.0, ht = 0.0;
    plgspa(&x0, &x1, &y0, &y1);
    plgchr(&def, &ht);
    const PLFLT width = 0.96 * (x1 - x0);  // mm, the viewport above
    const PLFLT len = 0.6 * ht * static_cast<PLFLT>(fig.title.size());
    if (len > width && def > 0.0) plschr(0.0, ht / def * width / len);
  }
  plmtex("t", 1.5, 0.5, 0.5, fig.title.c_str());
  plend();
  runtime::commit_durably(tmp, path);
}

}  // namespace terra::plot
