// terra::calibrate the closed loop's reports and its work directory: the answer as one JSON object
// (deterministic: no times, no paths), the tables a reader of the paper's §3.3 expects, the
// calibrated material file (TOML), the progress line, the --factor parser, the options' rules and
// the analytic stand-in response. `terra calibrate repose` parses, calls and prints.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "terra/calibrate/design.hpp"
#include "terra/calibrate/loop.hpp"
#include "terra/dem/paper_materials.hpp"

namespace terra::calibrate {

/// The sand the calibrated contact parameters belong to (the paper's Table 5 unless the response's).
struct Sand {
  double radius = dem::paper::sand_radius;
  double density = dem::paper::sand_density;
  double youngs_modulus = dem::paper::sand_youngs_modulus;
  double poisson = dem::paper::sand_poisson;
  double restitution = dem::paper::sand_restitution;
  double static_friction = dem::paper::sand_static_friction;
  double rolling_friction = dem::paper::sand_rolling_friction;
};

/// NAME=LOW:HIGH (parse_factor) for one of the three contact parameters, within its physical
/// domain. Throws bad_input naming `factor`.
auto contact_factor(const std::string& spec) -> Factor;
/// The factors as given (the paper's GEMM ranges when none), each named once, at least two.
auto loop_factors(const std::vector<std::string>& specs) -> std::vector<Factor>;
/// Throws bad_input naming the option (target, levels, centre_points, verify, seeds_per_run,
/// tolerance, jobs) that breaks its rule.
void validate(const LoopOptions& o);

/// The loop's progress line.
auto progress_text(const LoopProgress& p) -> std::string;
/// The answer as one JSON object, and the tables (the paper's Tables 2 and 3, the fit, the optimum,
/// the check).
auto result_json(const LoopResult& r, const std::string& response_desc, const Sand& sand) -> std::string;
auto result_table(const LoopResult& r, const std::string& response_desc) -> std::string;
/// The calibrated material file; `command` is the provenance (the options the answer depends on),
/// `producer` the program ("terra 0.x").
auto material_toml(const LoopResult& r, const std::string& response_desc, const Sand& sand,
                   const std::vector<std::string>& command, const std::string& producer) -> std::string;
/// Why a loop that did not converge did not, and what to do.
auto not_converged_message(const LoopResult& r) -> std::string;

/// The analytic stand-in of the DEM repose test: the paper's Table 3 surface plus Gaussian noise
/// of sd `noise` (degrees), each run sleeping `delay_s` (a test of long runs); the factors not
/// calibrated at `fixed`'s values.
auto quadratic_response(const std::vector<Factor>& factors, double noise, double delay_s, const Sand& fixed) -> Response;

/// The work directory of a calibration: runs.jsonl (the run store), result.json, report.txt and
/// calibrated_sand.toml. Created (with the temporaries of a killed process removed) by prepare().
struct WorkDirectory {
  std::filesystem::path dir;
  [[nodiscard]] auto runs() const -> std::string { return (dir / "runs.jsonl").string(); }
  [[nodiscard]] auto result() const -> std::string { return (dir / "result.json").string(); }
  [[nodiscard]] auto report() const -> std::string { return (dir / "report.txt").string(); }
  [[nodiscard]] auto material() const -> std::string { return (dir / "calibrated_sand.toml").string(); }
  /// Throws bad_input naming `work` when empty, io when it cannot be created.
  void prepare() const;
  /// result.json and report.txt, each written durably.
  void write_results(const std::string& json, const std::string& table) const;
};

}  // namespace terra::calibrate
