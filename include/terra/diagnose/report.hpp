// The diagnosis as one JSON object (MODEL.md §10): what `terra diagnose --json` prints and the
// Python binding returns.
#pragma once

#include <string>

#include "terra/diagnose/data.hpp"
#include "terra/diagnose/diagnose.hpp"

namespace terra::diagnose {

/// effect, parameters, standard_errors, rmse_before/after, holdout_rmse_before/after, rmse_given,
/// candidates (name, holdout_rmse, rmse, aicc, f_statistic, p_value, ...), the test, folds, the
/// residual summaries before and after, and `seconds` (the caller's timing).
auto to_json(const Diagnosis& dg, const Dataset& data, double seconds) -> std::string;

}  // namespace terra::diagnose
