// The slip sweep of `terra sweep` (the main job: MODEL.md §10): the model solved at every load and
// slip (each load's slips warm-started in order, bekker::sweep), the points that could not be
// solved named, and the reports: the table, the CSV and the figure (as data for terra/plot).
// Target terra::io.
#pragma once

#include <string>
#include <vector>

#include "terra/core/params.hpp"
#include "terra/core/slip.hpp"
#include "terra/io/model_file.hpp"
#include "terra/plot/figure.hpp"

namespace terra::io {

/// The sweep's states, one list per load, and "load W N, slip S: reason" for each point not solved.
struct SlipSweep {
  std::vector<double> loads;
  std::vector<std::vector<WheelState<double>>> rows;
  std::vector<std::string> failures;
  std::size_t points = 0;
};

/// Solve spec at each load and slip. Throws bad_input (ModelSpec::check_operating_point) for a
/// load or slip outside the model's domain; a point the soil cannot carry is a failure, not an error.
auto run_slip_sweep(const ModelSpec& spec, const std::vector<double>& loads, const std::vector<Slip>& slips) -> SlipSweep;
/// The table (slips in convention c), the CSV (the convention's line, the §10 columns, a row a
/// state) and the figure (DP, torque and sinkage against slip, a line a load).
auto sweep_table(const SlipSweep& s, const std::string& model, SlipConvention c) -> std::string;
auto sweep_csv(const SlipSweep& s, SlipConvention c) -> std::string;
auto sweep_figure(const SlipSweep& s, const std::string& model, SlipConvention c) -> plot::Figure;
/// "N of M points could not be solved:" and each failure on a line of its own.
auto failure_message(const SlipSweep& s) -> std::string;

}  // namespace terra::io
