#include "common.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/json.hpp"
#include "terra/core/error.hpp"

namespace terra::cli {

void add_model_options(CLI::App& app, ModelOptions& o) {
  app.add_option("--model", o.files,
                 "Model TOML files ([soil], [wheel], [contact], [effects]), merged in order "
                 "(default: bundled dry sand, 205/55 R16 slick, seed-paper contact rule)")
      ->expected(1, -1);
  app.add_option("--set", o.overrides, "Override a field, e.g. --set soil.n=0.8 (repeatable)");
}

auto models_dir() -> std::string {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "terra" / "models";
    if (fs::exists(installed / "soils", ec)) return installed.string();
  }
  if (fs::exists(fs::path(TERRA_SOURCE_MODELS_DIR) / "soils", ec)) return TERRA_SOURCE_MODELS_DIR;
  return TERRA_INSTALL_MODELS_DIR;
}

auto load(const ModelOptions& o) -> io::ModelSpec {
  std::vector<std::string> files = o.files;
  if (files.empty()) {
    const std::string d = models_dir();
    files = {d + "/soils/dry_sand.toml", d + "/wheels/205_55_R16_slick.toml", d + "/contact/seed_paper.toml"};
  }
  return io::load_model(files, o.overrides);
}

// The model of the vehicle commands (terra launch, terra brake): LETE sand, a dry sand firm enough
// for a car, unless --model is given. The bundled default soil (LLL dry sand) sinks a 205/55 R16
// at a quarter car's 3924 N by 131 mm and gives DP < 0 below 36 % slip: a car is stuck there
// whatever its torque does (validation/README.md, wheel dynamics).
auto vehicle_model(ModelOptions mo) -> io::ModelSpec {
  if (mo.files.empty()) {
    const std::string d = models_dir();
    mo.files = {d + "/soils/lete_sand.toml", d + "/wheels/205_55_R16_slick.toml", d + "/contact/seed_paper.toml"};
  }
  return load(mo);
}

void add_slip_convention(CLI::App& app, SlipConvention& c) {
  app.add_option_function<std::string>(
         "--slip-convention",
         [&c](const std::string& v) {
           const auto p = parse_slip_convention(v);
           if (!p)
             raise(errc::bad_input, fmt::format("field '--slip-convention' = \"{}\": must be terra (i = 1 - v/(omega r)) "
                                                "or skid ((omega r - v)/max(v, omega r), -1 locked)",
                                                v));
           c = *p;
         },
         "Slip convention of every slip read and written: terra (i = 1 - v/(omega r), the default) or skid "
         "((omega r - v)/max(v, omega r): -1 a locked wheel, 1 spinning in place)")
      ->type_name("terra|skid");
}


namespace {
auto to_double(std::string_view s, const char* field, const std::string& whole) -> double {
  double v = 0.0;
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v)) {
    raise(errc::bad_input, fmt::format("field '{}' = \"{}\": \"{}\" is not a number", field, whole, s));
  }
  return v;
}
}  // namespace

auto parse_range(const std::string& spec, const char* field) -> std::vector<double> {
  const auto c1 = spec.find(':');
  const auto c2 = c1 == std::string::npos ? std::string::npos : spec.find(':', c1 + 1);
  if (c1 == std::string::npos) return {to_double(spec, field, spec)};  // a single value
  if (c2 == std::string::npos) {
    raise(errc::bad_input, fmt::format("field '{}' = \"{}\": expected START:STOP:STEP, e.g. 0:0.6:0.05", field, spec));
  }
  const double a = to_double(std::string_view(spec).substr(0, c1), field, spec);
  const double b = to_double(std::string_view(spec).substr(c1 + 1, c2 - c1 - 1), field, spec);
  const double h = to_double(std::string_view(spec).substr(c2 + 1), field, spec);
  if (!(h > 0.0)) raise(errc::bad_input, fmt::format("field '{}' = \"{}\": STEP must be > 0", field, spec));
  if (!(b >= a)) raise(errc::bad_input, fmt::format("field '{}' = \"{}\": STOP must be >= START", field, spec));
  const double count = std::floor((b - a) / h + 1e-9) + 1.0;
  if (count > 1e6) raise(errc::bad_input, fmt::format("field '{}' = \"{}\": more than 10^6 points", field, spec));
  std::vector<double> v;
  for (int k = 0; k < static_cast<int>(count); ++k) {
    double x = a + k * h;
    if (std::abs(x) < 1e-12 * h) x = 0.0;
    x = std::strtod(fmt::format("{:.12g}", x).c_str(), nullptr);  // 0.3, not 0.30000000000000004 (3 x 0.1)
    v.push_back(x);
  }
  return v;
}

auto parse_list(const std::string& spec, const char* field) -> std::vector<double> {
  std::vector<double> v;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const auto comma = spec.find(',', start);
    const auto end = comma == std::string::npos ? spec.size() : comma;
    v.push_back(to_double(std::string_view(spec).substr(start, end - start), field, spec));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return v;
}

auto describe(const io::ModelSpec& m) -> std::string { return m.description(); }

Progress::Progress(bool forced)
    : tty_(::isatty(STDERR_FILENO) == 1), on_(tty_ || forced), t0_(std::chrono::steady_clock::now()), last_(t0_) {}

void Progress::say(std::string_view line, bool force) {
  if (!on_) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < 1.0) return;
  last_ = now;
  if (tty_) fmt::print(stderr, "\r\033[K{}", line);
  else fmt::print(stderr, "{}\n", line);
  std::fflush(stderr);
  pending_ = tty_;
}

void Progress::clear() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (pending_) fmt::print(stderr, "\r\033[K");
  std::fflush(stderr);
  pending_ = false;
}

void Progress::finish() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (pending_) fmt::print(stderr, "\n");
  std::fflush(stderr);
  pending_ = false;
}

auto Progress::seconds() const -> double {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

}  // namespace terra::cli
