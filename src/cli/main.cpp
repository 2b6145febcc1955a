// terra: wheel–soil terramechanics from the command line. Exit status: 0 success, 2 bad input
// (the message names the field, its value, the rule and the file), 1 otherwise.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>

#include "commands.hpp"
#include "terra/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"terra — how a wheel or tire behaves on sand and soft soil (Bekker–Wong–Janosi model)", "terra"};
  app.set_version_flag("--version", TERRA_VERSION);
  app.require_subcommand(1);
  terra::cli::setup_solve(app);
  terra::cli::setup_sweep(app);
  terra::cli::setup_diagnose(app);
  terra::cli::setup_synth(app);
  terra::cli::setup_launch(app);
  terra::cli::setup_brake(app);
  terra::cli::setup_rsm(app);
  terra::cli::setup_calibrate(app);
  terra::cli::setup_compare(app);
  terra::cli::setup_bevameter(app);
#ifdef TERRA_HAVE_DEM
  terra::cli::setup_dem(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const terra::error& e) {
    fmt::print(stderr, "terra: error: {}\n", e.what());
    switch (e.code()) {
      case terra::errc::bad_input:
      case terra::errc::wheel_buried:
      case terra::errc::io:
        return 2;
      default:
        return 1;
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "terra: internal error: {}\n", e.what());
    return 1;
  }
  return 0;
}
