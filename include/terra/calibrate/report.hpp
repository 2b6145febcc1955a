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

}  // namespace terra::calibrate
