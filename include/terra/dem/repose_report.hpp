// terra::dem the repose test's reports: the side view of a heap with its fitted flank (as data for
// terra/plot), its final state for VTK, and the JSON object and text table of `terra dem repose`.
#pragma once

#include <cstdint>
#include <string>

#include "terra/dem/repose.hpp"
#include "terra/plot/figure.hpp"

namespace terra::dem {

/// Every sphere centre of r projected onto the x–z plane with the fitted flank on both sides;
/// the title gives the series' angle (mean ± sd of `runs` runs; sd NaN: one run).
auto repose_figure(const ReposeResult& r, const ReposeSettings& s, double mean, double sd, std::size_t runs) -> plot::Figure;
/// Write r's final state as legacy VTK PolyData (ParaView), at the density of s.
void write_repose_vtk(const std::string& path, const ReposeResult& r, const ReposeSettings& s);

/// What the reports say besides the runs.
struct ReposeReportHead {
  bool coarse = false;
  std::uint64_t first_seed = 1;
  int threads = 1;
  double seconds = 0.0;
};
/// The JSON object of `terra dem repose --json` and its text table.
auto repose_json(const ReposeSeries& series, const ReposeSettings& s, const ReposeReportHead& h) -> std::string;
auto repose_text(const ReposeSeries& series, const ReposeSettings& s, const ReposeReportHead& h) -> std::string;

}  // namespace terra::dem
