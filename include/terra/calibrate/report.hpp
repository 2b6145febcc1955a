// The response surface for people: the ANOVA report as Design-Expert prints it, the same as one
// JSON object, and a design's run sheet (what `terra rsm fit` and `terra rsm design` print; the
// closed loop's reports use them too).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "terra/calibrate/optimize.hpp"
#include "terra/calibrate/surface.hpp"

namespace terra::calibrate {

/// The two-sided 95 % quantile of Student's t with df degrees of freedom (the coefficients' CIs).
auto t_quantile_975(double df) -> double;

/// The fit's report: factors, ANOVA, fit statistics, coefficients with 95 % CIs, both equations,
/// and the target's optimisation where `opt` holds one. `data` names the runs' file.
auto surface_text(const Surface& s, const std::string& data, const std::string& response,
                  const std::optional<Optimum>& opt, const OptimizeOptions& oo) -> std::string;
/// The same as one JSON object (compact separators, shortest numbers).
auto surface_json(const Surface& s, const std::string& data, const std::string& response,
                  const std::optional<Optimum>& opt, const OptimizeOptions& oo) -> std::string;

/// A design's run sheet as CSV: two comment lines, then std_order, run_order, the coded and the
/// actual level of each factor, in run order (`run[i]`: design row i's run number, 1-based).
auto run_sheet_csv(const std::vector<Factor>& factors, const Eigen::MatrixXd& coded, const Eigen::MatrixXd& actual,
                   const std::vector<std::size_t>& run, const std::string& type, bool randomise, std::uint64_t seed)
    -> std::string;

/// What a run sheet is asked for: the design (box-behnken, ccd, factorial, steepest-ascent), its
/// centre points (-1: the design's own 5 or 6, 0 for a factorial), the run order's seed, the
/// levels (0: the design's own), the ccd's axial distance (0: rotatable), the path's gradient
/// (empty: along the ranges) and step. Errors name these members.
struct DesignRequest {
  std::string type = "box-behnken";
  int centre_points = -1;
  std::uint64_t seed = 1;
  int levels = 0;
  double alpha = 0.0;
  std::vector<double> gradient;
  double step = 1.0;
};

/// The run sheet of a design: its CSV (run_sheet_csv, in a random run order but for a path) and
/// the number of runs.
struct RunSheet {
  std::string csv;
  std::size_t runs = 0;
};
auto design_runs(const std::vector<Factor>& factors, const DesignRequest& r) -> RunSheet;

}  // namespace terra::calibrate
