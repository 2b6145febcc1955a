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

/// A fitted effect or refit in terms an engineer can check against the soil and the wheel: "the
/// rim-soil interface shears at tan δ = 0.29 (δ = 16°), below the soil's φ = 23.2° (tan φ 0.43)".
/// `m` is the model the value belongs to (its other parameters), `given` the model before the fit
/// (a refit's "not the given ...").
auto explain(Param p, double value, const Model<double>& m, const Model<double>& given) -> std::string;

}  // namespace terra::diagnose
