// The analytic model beside a DEM sweep (`terra compare`, Python's Model.compare): the model
// solved at each of the sweep's slips under the sweep's load, each point from the cold start as a
// single `terra solve` at that slip; the tires of a comparison and its reports (the table, the CSV,
// the JSON object and the figure as data for terra/plot). Target terra::io.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "terra/core/params.hpp"
#include "terra/core/slip.hpp"
#include "terra/io/model_file.hpp"
#include "terra/io/sweep_csv.hpp"
#include "terra/plot/figure.hpp"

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

/// A comparison: DEM sweeps (tire name, sweep.csv), wheel files for some of them (the others:
/// models_dir/wheels/205_55_R16_NAME.toml), the sand's soil file, the contact rule and overrides.
struct CompareRequest {
  std::vector<std::pair<std::string, std::string>> dem;
  std::vector<std::pair<std::string, std::string>> wheels;
  std::string soil;
  std::string contact;
  std::vector<std::string> overrides;
  std::string models_dir;
  double load = 1000.0;
};

/// One tire of a comparison: its DEM points and the model at them.
struct CompareTire {
  std::string name;
  std::vector<SweepPoint> dem;
  std::vector<WheelState<double>> model;
  std::vector<std::string> failed;
  std::string description;  ///< the model's (ModelSpec::description)
};

/// Read the sweeps and solve the model at their points. Throws bad_input naming `load` or a
/// file's field, io for a file that cannot be read.
auto compare_tires(const CompareRequest& r) -> std::vector<CompareTire>;
auto compare_text(const std::vector<CompareTire>& tires) -> std::string;
auto compare_csv(const std::vector<CompareTire>& tires, SlipConvention c) -> std::string;
auto compare_json(const std::vector<CompareTire>& tires, const CompareRequest& r, SlipConvention c) -> std::string;
/// Drawbar pull, torque and sinkage against slip: the DEM's points ± sd and the model's lines.
auto compare_figure(const std::vector<CompareTire>& tires, double load) -> plot::Figure;

}  // namespace terra::io
