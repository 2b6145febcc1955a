// What the subcommands share: model options, number formatting, atomic writes, the error boundary.
#pragma once

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "terra/core/error.hpp"
#include "terra/core/params.hpp"
#include "terra/core/slip.hpp"
#include "common/json.hpp"
#include "terra/io/model_file.hpp"
#include "terra/runtime/durable.hpp"  // runtime::write_durably: every file the CLI writes

namespace terra::cli {

/// A number in an error message or a settings echo: the shortest text that reads back to it.
inline auto num(double v) -> std::string { return fmt::format("{}", v); }

/// A JSON document as the DEM commands print it (10 significant digits).
inline auto dump(const json::Value& j) -> std::string { return json::dump(j, json::Digits::g10); }

/// --model FILE... and --set KEY=VALUE, shared by every command that takes a model.
struct ModelOptions {
  std::vector<std::string> files;
  std::vector<std::string> overrides;
};

/// Register --model and --set on a subcommand.
void add_model_options(CLI::App& app, ModelOptions& o);

/// Load the model (the bundled default — dry sand, 205/55 R16 slick, the seed's contact rule —
/// when no --model is given).
auto load(const ModelOptions& o) -> io::ModelSpec;

/// The model of the vehicle commands (terra launch, terra brake): LETE sand, firm enough for a car,
/// unless --model is given.
auto vehicle_model(ModelOptions mo) -> io::ModelSpec;

/// The bundled models directory (installed share/terra/models, or the source tree's models/).
auto models_dir() -> std::string;

/// A state's slip in convention c.
inline auto slip_of(const WheelState<double>& s, SlipConvention c) -> double {
  return c == SlipConvention::skid ? s.skid : s.slip;
}


/// Register --slip-convention terra|skid (default terra) on a subcommand.
void add_slip_convention(CLI::App& app, SlipConvention& c);


/// Parse "START:STOP:STEP" (inclusive of STOP) and "N[,N...]". Throw terra::error(bad_input).
auto parse_range(const std::string& spec, const char* field) -> std::vector<double>;
auto parse_list(const std::string& spec, const char* field) -> std::vector<double>;

/// The progress line of a long run on stderr: rewritten in place on a terminal, one line per
/// report otherwise, and silent when stderr is not a terminal unless forced (--progress). Lines
/// come at most once a second unless forced; safe to call from several threads.
class Progress {
 public:
  explicit Progress(bool forced);
  void say(std::string_view line, bool force = false);
  /// Clear a terminal's line (before the results are printed).
  void clear();
  /// Keep a terminal's last line and end it (before an error message or the results).
  void finish();
  /// Seconds since construction.
  [[nodiscard]] auto seconds() const -> double;
  [[nodiscard]] auto shown() const noexcept -> bool { return on_; }

 private:
  bool tty_;
  bool on_;
  std::chrono::steady_clock::time_point t0_, last_;
  bool pending_ = false;
  std::mutex mutex_;
};

/// The CLI's option for each library setting a command sets: (setting, flag).
using FlagNames = std::vector<std::pair<std::string, std::string>>;

/// f run so that a library field error naming a setting of `names` names its flag instead (the
/// library's errors name settings; the command line's name options).
template <class F>
auto naming_flags(FlagNames names, F f) {
  return [names = std::move(names), f = std::move(f)]() {
    try {
      f();
    } catch (const terra::error& e) {
      // the setting's name, or the name and a qualifier ("factor restitution": "--factor restitution")
      if (const field_problem* p = e.problem())
        for (const auto& [setting, flag] : names)
          if (p->field == setting || p->field.rfind(setting + " ", 0) == 0)
            throw renamed_field(e, p->field, flag + p->field.substr(setting.size()));
      throw;
    }
  };
}

/// A short description of the model for headers: "205/55 R16 slick on Dry sand (LLL)".
auto describe(const io::ModelSpec& m) -> std::string;

}  // namespace terra::cli
