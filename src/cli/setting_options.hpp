// Command-line options bound to the rows of a DEM settings table (terra/dem/fields.hpp): an
// option's flag is its row's name with '-' for '_' unless the command gives another, its value
// is checked by the library's rule, and a library error naming the row names the flag.
#pragma once

#include <CLI/CLI.hpp>

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common.hpp"
#include "terra/dem/fields.hpp"

namespace terra::cli {

template <class S>
class SettingOptions {
 public:
  /// Options of `app`; `shown` gives the defaults the help shows (a struct's own).
  explicit SettingOptions(CLI::App& app, const S& shown = S{}) : app_(&app), values_(shown) {}
  SettingOptions(const SettingOptions&) = delete;
  auto operator=(const SettingOptions&) -> SettingOptions& = delete;

  /// Add the option of the row `name` (a logic error if S has none); show_default: the help
  /// shows `shown`'s value (not where the default is a scale's).
  auto add(std::string_view name, const std::string& help, std::string flag = {}, bool show_default = true) -> CLI::Option* {
    const dem::Setting<S>* row = dem::setting_row<S>(name);
    if (row == nullptr) throw std::logic_error("no setting " + std::string(name));
    if (flag.empty()) {
      flag = "--";
      for (const char c : name) flag += c == '_' ? '-' : c;
    }
    CLI::Option* o = app_->add_option(flag, values_.*(row->member), help);
    if (show_default) o->capture_default_str();
    bound_.push_back({row, o});
    flags_.emplace_back(row->name, flag);
    return o;
  }

  /// Copy the values given on the command line into s (the others keep s's own).
  void apply(S& s) const {
    for (const auto& [row, o] : bound_)
      if (o->count() > 0) s.*(row->member) = values_.*(row->member);
  }
  /// Was the row's option given?
  [[nodiscard]] auto given(std::string_view name) const -> bool {
    for (const auto& [row, o] : bound_)
      if (name == row->name) return o->count() > 0;
    return false;
  }
  /// The value of the row's option as parsed (its shown default when not given).
  [[nodiscard]] auto value(std::string_view name) const -> double { return values_.*(dem::setting_row<S>(name)->member); }
  /// (row, flag) of every option, for naming_flags.
  [[nodiscard]] auto flags() const -> const FlagNames& { return flags_; }

 private:
  CLI::App* app_;
  S values_;
  std::vector<std::pair<const dem::Setting<S>*, CLI::Option*>> bound_;
  FlagNames flags_;
};

}  // namespace terra::cli
