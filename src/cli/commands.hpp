// One setup function per subcommand (CLI11's subcommand-in-files pattern).
#pragma once

#include <CLI/CLI.hpp>

namespace terra::cli {

void setup_solve(CLI::App& app);
void setup_sweep(CLI::App& app);
void setup_diagnose(CLI::App& app);
void setup_synth(CLI::App& app);
void setup_dem(CLI::App& app);
/// terra dem tire / bin / sweep (bin.cpp), under the dem subcommand.
void setup_dem_bin(CLI::App& dem);
/// terra dem bevameter (bevameter.cpp), under the dem subcommand.
void setup_dem_bevameter(CLI::App& dem);
void setup_launch(CLI::App& app);
/// terra brake: the braked quarter vehicle (brake.cpp).
void setup_brake(CLI::App& app);
void setup_rsm(CLI::App& app);
void setup_calibrate(CLI::App& app);
/// terra compare: DEM sweeps beside the analytic model (compare.cpp).
void setup_compare(CLI::App& app);
/// terra bevameter fit: soil identification from a bevameter's CSV files (bevameter_fit.cpp).
void setup_bevameter(CLI::App& app);

}  // namespace terra::cli
