// The analytic model beside a DEM sweep (`terra compare`, Python's Model.compare): the model
// solved at each of the sweep's slips under the sweep's load, each point from the cold start as a
// single `terra solve` at that slip. Target terra::io.
#pragma once

#include <string>
#include <vector>

#include "terra/core/params.hpp"
#include "terra/io/model_file.hpp"
#include "terra/io/sweep_csv.hpp"

namespace terra::io {

/// The model at the points of one DEM sweep, in the sweep's order.
struct ModelAtPoints {
  /// One state a point; where the solve failed, its slip with NaN pull, torque and sinkage.
  std::vector<WheelState<double>> states;
  /// "slip S: reason" for each point that failed (bekker::failure_reason).
  std::vector<std::string> failed;
};

/// Solve `spec` at load W (N) and each point's slip. Throws terra::error(bad_input) when W or a
/// slip is outside the model's domain (ModelSpec::check_operating_point).
auto model_at_points(const ModelSpec& spec, const std::vector<SweepPoint>& dem, double load) -> ModelAtPoints;

}  // namespace terra::io
