// Runs from a CSV file: one column per factor (actual units) and a response column, a header row,
// `#` comment lines and blank lines allowed.
#pragma once

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace terra::calibrate {

struct Runs {
  Eigen::MatrixXd x;  ///< runs × the requested columns, in the order asked for
  Eigen::VectorXd y;
  std::vector<int> lines;  ///< the file line of each run
};

/// Read `columns` and `response` from CSV text; `file` names it in messages (FILE:LINE for cells).
/// Throws terra::error(bad_input) for a missing column, a non-numeric or empty cell, a short row.
auto parse_runs(const std::string& text, const std::vector<std::string>& columns, const std::string& response,
                const std::string& file) -> Runs;
/// The same from a file (terra::error(io) when it cannot be read).
auto read_runs(const std::string& path, const std::vector<std::string>& columns, const std::string& response)
    -> Runs;

}  // namespace terra::calibrate
