// terra::error — the one error type of the library, and its codes (shared with the C API).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace terra {

/// Error codes. The numeric values are part of the C API (bindings/c/terra.h) and must not change.
enum class errc : int {
  ok = 0,
  bad_input = 1,    ///< a field breaks its rule (CLI exit status 2)
  wheel_buried = 2, ///< the soil cannot carry the load at theta1 = pi/2 (CLI exit status 2)
  no_convergence = 3, ///< a solver ran out of iterations (CLI exit status 1)
  io = 4,           ///< a file could not be read or written (CLI exit status 2 for reads)
  internal = 5,     ///< a bug (CLI exit status 1)
};

/// Short name of an error code, as the C API and the error catalogue print it.
constexpr auto errc_name(errc c) noexcept -> const char* {
  switch (c) {
    case errc::ok: return "ok";
    case errc::bad_input: return "bad_input";
    case errc::wheel_buried: return "wheel_buried";
    case errc::no_convergence: return "no_convergence";
    case errc::io: return "io";
    case errc::internal: return "internal";
  }
  return "unknown";
}

/// The parts of a field error: which field (a setting's name, as the library knows it), its value,
/// the rule it breaks and the file it came from (empty when it did not come from a file).
struct field_problem {
  std::string field, value, rule, file;
};

/// What went wrong, where: the field, its value, the rule it breaks and the file it came from.
class error : public std::runtime_error {
 public:
  error(errc code, const std::string& message) : std::runtime_error(message), code_(code) {}
  error(errc code, const std::string& message, field_problem problem)
      : std::runtime_error(message), code_(code), problem_(std::move(problem)), has_problem_(true) {}

  /// The error code (also the C API's status).
  [[nodiscard]] auto code() const noexcept -> errc { return code_; }
  /// The field error's parts, or nullptr when the error is not about one field (raise_field).
  [[nodiscard]] auto problem() const noexcept -> const field_problem* { return has_problem_ ? &problem_ : nullptr; }

 private:
  errc code_;
  field_problem problem_;
  bool has_problem_ = false;
};

/// The only throw site for terra::error (fmt's report_error habit): not constexpr on purpose.
[[noreturn]] inline void raise(errc code, const std::string& message) { throw error(code, message); }

/// The message of a field error: "FILE: field 'soil.n' = -1: must satisfy 0 < n <= 3".
inline auto field_message(const field_problem& p) -> std::string {
  std::string m;
  if (!p.file.empty()) m.append(p.file).append(": ");
  m.append("field '").append(p.field).append("' = ").append(p.value).append(": ").append(p.rule);
  return m;
}

/// A field that breaks a rule: "FILE: field 'soil.n' = -1: must satisfy 0 < n <= 3".
[[noreturn]] inline void raise_field(std::string_view field, std::string_view value, std::string_view rule,
                                     std::string_view file = {}) {
  field_problem p{std::string(field), std::string(value), std::string(rule), std::string(file)};
  std::string m = field_message(p);
  throw error(errc::bad_input, m, std::move(p));
}

/// The same error with its field renamed (a front end naming its own option for a setting); an
/// error that is not about a field, or about another one, comes back as it was.
inline auto renamed_field(const error& e, std::string_view from, std::string_view to) -> error {
  const field_problem* p = e.problem();
  if (p == nullptr || p->field != from) return e;
  field_problem q = *p;
  q.field = std::string(to);
  std::string m = field_message(q);
  return {e.code(), m, std::move(q)};
}

}  // namespace terra
