// The wheel FMU's variables and its one computation, shared by the FMU binary (fmi2_wheel.cpp) and
// the program that writes its modelDescription.xml (describe.cpp), so that the two cannot differ.
//
// Parameters (causality parameter, variability fixed: set before fmi2ExitInitializationMode):
//   every row of the model's field table (terra/core/params.hpp) under its model-file key,
//   "soil.k_phi", in the file's unit (degrees for soil.friction_angle_deg); soil.pressure_law and
//   contact.braked_shear as integers (0 bekker / 1 reece; 0 janosi / 1 wong); model_file, model TOML
//   files separated by ';' (relative paths from the FMU's resources/models) read before the
//   parameters that the master set; slip_from_speeds, slip_convention, min_speed and warm_start.
// Inputs: omega (rad/s), v (m/s), load (N), slip (-).
// Outputs: drawbar_pull, torque, sinkage, theta1, theta_m, theta2, thrust, resistance, dp_over_w,
//   load_check, skid (the slip solved, skid convention), status (terra_status) and iterations.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "terra/core/params.hpp"
#include "terra/core/slip.hpp"

namespace terra::fmu {

enum class Type { real, integer, boolean, string };
enum class Causality { parameter, input, output };

/// Everything an instance holds that a variable reads or writes.
struct Values {
  Model<double> model{};          ///< the parameters
  std::string model_file;         ///< ';'-separated model files, "" for none
  bool slip_from_speeds = false;  ///< the slip from omega and v (skid convention), else the slip input
  int slip_convention = 0;        ///< of the slip input: 0 terra's i, 1 the skid convention
  double min_speed = 0.01;        ///< m/s: the slip's denominator max(v, omega r, min_speed)
  bool warm_start = true;         ///< each solve starts from the previous theta1
  double omega = 0.0, v = 1.0, load = 1000.0, slip = 0.2;  ///< inputs
  WheelState<double> state{};     ///< the last solve's outputs
  int status = 0;                 ///< terra_status of the last solve (0 ok)
};

/// One FMI variable: its name, value reference (numbered per type), kind and how it is read and
/// written (a parameter's or an input's setter; outputs have none).
struct Variable {
  std::string name;
  unsigned vr = 0;
  Type type = Type::real;
  Causality causality = Causality::parameter;
  std::string description;
  std::function<double(const Values&)> get;          ///< real, integer and boolean values (as double)
  std::function<void(Values&, double)> set;          ///< empty for outputs
  std::function<const std::string&(const Values&)> get_string;
  std::function<void(Values&, const std::string&)> set_string;
  double min = -1e300, max = 1e300;                   ///< integers' declared range
};

/// The variables, in the order of modelDescription.xml (its 1-based index is position + 1).
auto variables() -> const std::vector<Variable>&;

/// The bundled default model (dry sand, 205/55 R16 slick, the seed paper's contact rule: terra
/// solve's default), the inputs at a driving slip of 0.2 at 1000 N, and omega for that slip at v.
auto default_values() -> Values;

/// The text of the default model files (compiled in), and the GUID of this build.
auto default_model_text() -> const char*;
auto guid() -> const char*;

/// Solve at the inputs: the state and status, or a message naming the input or field.
struct Outcome {
  int status = 0;  ///< terra_status
  std::string message;
};
auto compute(Values& values) noexcept -> Outcome;

/// The slip the inputs give (skid convention when slip_from_speeds), or a message.
auto slip_of(const Values& values, std::string& message) -> std::optional<Slip>;

}  // namespace terra::fmu
