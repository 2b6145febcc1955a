// A real bevameter's CSV files and the soil fitted to them (terra/bevameter/data.hpp); the readers
// are fuzzed by tests/fuzz/fuzz_bevameter_csv.cpp.
#include "terra/bevameter/data.hpp"

#include <fmt/format.h>

#include <algorithm>

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <utility>

#include "terra/core/error.hpp"
#include "terra/io/csv.hpp"

namespace terra::bevameter {
namespace {

using io::csv_split;
using io::csv_trim;
using io::CsvLines;

auto number(std::string_view s) -> std::optional<double> {
  double v = 0.0;
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || p != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

[[noreturn]] void fail(std::string_view file, int line, std::string_view field, std::string_view value, std::string_view rule) {
  raise_field(field, fmt::format("'{}'", value.substr(0, 80)), rule, fmt::format("{}:{}", file, line));
}

// One kind of CSV: its three columns (the key that groups the rows into curves first), each
// with its rule.
struct Column {
  const char* name;
  bool (*ok)(double);
  const char* rule;
};
struct Layout {
  const char* what;  // "plate sinkage", in messages
  std::array<Column, 3> col;
  const char* key_rule;  // the rule on the number of curves
};

// The rows of a CSV of `layout`, grouped into curves by the first column (in the order of their
// first row): (key, x[], y[]) each.
struct Group {
  double key = 0.0;
  int first_line = 0;
  std::vector<double> x, y;
};
auto parse(std::string_view text, std::string_view name, const Layout& layout) -> std::vector<Group> {
  std::array<int, 3> at{-1, -1, -1};
  std::size_t width = 0;
  int header_line = 0;
  std::vector<Group> groups;
  CsvLines lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const int lineno = lines.number();
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string> f = csv_split(line);
    if (header_line == 0) {
      header_line = lineno;
      width = f.size();
      for (std::size_t k = 0; k < f.size(); ++k)
        for (std::size_t c = 0; c < 3; ++c)
          if (f[k] == layout.col[c].name) {
            if (at[c] >= 0) fail(name, lineno, "header", f[k], "must name each column once");
            at[c] = static_cast<int>(k);
          }
      for (std::size_t c = 0; c < 3; ++c)
        if (at[c] < 0)
          fail(name, lineno, "header", line.substr(0, 120),
               fmt::format("must have the columns {}, {}, {} (a {} CSV)", layout.col[0].name, layout.col[1].name,
                           layout.col[2].name, layout.what));
      continue;
    }
    if (f.size() != width)
      raise_field(fmt::format("line {}", lineno), fmt::format("{} cells", f.size()),
                  fmt::format("must have {} (as the header)", width), name);
    std::array<double, 3> v{};
    for (std::size_t c = 0; c < 3; ++c) {
      const std::string& cell = f[static_cast<std::size_t>(at[c])];
      const std::optional<double> x = number(cell);
      if (!x) fail(name, lineno, layout.col[c].name, cell, "must be a finite number");
      if (!layout.col[c].ok(*x)) fail(name, lineno, layout.col[c].name, cell, layout.col[c].rule);
      v[c] = *x;
    }
    Group* g = nullptr;
    for (Group& q : groups)
      if (q.key == v[0]) g = &q;
    if (g == nullptr) {
      g = &groups.emplace_back();
      g->key = v[0];
      g->first_line = lineno;
    }
    g->x.push_back(v[1]);
    g->y.push_back(v[2]);
  }
  if (header_line == 0)
    raise_field("header", "''", fmt::format("must name the columns {}, {}, {} (a {} CSV)", layout.col[0].name,
                                            layout.col[1].name, layout.col[2].name, layout.what),
                name);
  if (groups.size() < 2)
    raise_field(layout.col[0].name, fmt::format("{} distinct value{}", groups.size(), groups.size() == 1 ? "" : "s"),
                layout.key_rule, name);
  for (const Group& g : groups)
    if (g.x.size() < 3)
      fail(name, g.first_line, layout.col[0].name, fmt::format("{}", g.key),
           fmt::format("must have at least 3 rows ({} found)", g.x.size()));
  return groups;
}

auto positive(double v) -> bool { return v > 0.0; }
auto non_negative(double v) -> bool { return v >= 0.0; }
auto any(double) -> bool { return true; }

constexpr Layout plate_layout{"plate sinkage",
                              {Column{"plate_width_m", positive, "must be > 0 (m)"},
                               Column{"sinkage_m", non_negative, "must be >= 0 (m)"},
                               Column{"pressure_Pa", any, "must be a finite number (Pa)"}},
                              "must have at least two distinct plate widths (k_c and k_phi need two)"};
constexpr Layout shear_layout{"shear-box",
                              {Column{"normal_stress_Pa", positive, "must be > 0 (Pa)"},
                               Column{"shear_displacement_m", non_negative, "must be >= 0 (m)"},
                               Column{"shear_stress_Pa", any, "must be a finite number (Pa)"}},
                              "must have at least two distinct normal stresses (c and phi need two)"};

auto read_text(const std::string& path, const char* what) -> std::string {
  std::ifstream f(path, std::ios::binary);
  if (!f) raise(errc::io, fmt::format("{}: cannot open the {} CSV", path, what));
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) raise(errc::io, fmt::format("{}: cannot read the {} CSV", path, what));
  return ss.str();
}

auto json_number(double v) -> nlohmann::json { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
auto json_list(const std::vector<double>& v) -> nlohmann::json {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(json_number(x));
  return a;
}
auto json_file(const std::string& s) -> nlohmann::json { return s.empty() ? nlohmann::json(nullptr) : nlohmann::json(s); }

}  // namespace

auto parse_plate_csv(std::string_view text, std::string_view name) -> std::vector<PlateCurve> {
  std::vector<PlateCurve> out;
  for (Group& g : parse(text, name, plate_layout)) out.push_back({g.key, std::move(g.x), std::move(g.y)});
  return out;
}

auto read_plate_csv(const std::string& path) -> std::vector<PlateCurve> {
  return parse_plate_csv(read_text(path, plate_layout.what), path);
}

auto parse_shear_csv(std::string_view text, std::string_view name) -> std::vector<ShearCurve> {
  std::vector<ShearCurve> out;
  for (Group& g : parse(text, name, shear_layout)) out.push_back({g.key, std::move(g.x), std::move(g.y)});
  return out;
}

auto read_shear_csv(const std::string& path) -> std::vector<ShearCurve> {
  return parse_shear_csv(read_text(path, shear_layout.what), path);
}

void validate(const FitOptions& o) {
  if (!(o.min_sinkage_m >= 0.0 && std::isfinite(o.min_sinkage_m)))
    raise_field("min_sinkage", fmt::format("{}", o.min_sinkage_m), "must be a finite number >= 0 (m)");
  if (!(o.max_sinkage_m > o.min_sinkage_m))
    raise_field("max_sinkage", fmt::format("{}", o.max_sinkage_m), fmt::format("must be > min_sinkage ({} m)", o.min_sinkage_m));
}

auto fit_soil(std::vector<PlateCurve> plates, std::vector<ShearCurve> shears, const FitOptions& o) -> SoilFit {
  validate(o);
  SoilFit f;
  f.options = o;
  // ln z needs z > 0 (the Bekker fit's range is closed: a sample at z = 0 would enter it).
  std::vector<PlateCurve> positive_z = plates;
  for (PlateCurve& c : positive_z) {
    PlateCurve k{c.width_m, {}, {}};
    for (std::size_t q = 0; q < c.sinkage_m.size(); ++q)
      if (c.sinkage_m[q] > 0.0) {
        k.sinkage_m.push_back(c.sinkage_m[q]);
        k.pressure_Pa.push_back(c.pressure_Pa[q]);
      }
    c = std::move(k);
  }
  f.bekker = fit_bekker(positive_z, o.min_sinkage_m, o.max_sinkage_m);
  f.janosi = fit_janosi(shears, nullptr);
  std::vector<double> sigma;
  for (const ShearCurve& c : shears) sigma.push_back(c.normal_stress_Pa);
  f.coulomb = fit_coulomb(sigma, f.janosi.tau_max, f.janosi.tau_max_cov);
  f.plates = std::move(plates);
  f.shears = std::move(shears);
  return f;
}

auto to_json(const SoilFit& f, const JsonFiles& files) -> std::string {
  using nlohmann::json;
  const BekkerFit& b = f.bekker;
  const JanosiFit& j = f.janosi;
  const CoulombFit& c = f.coulomb;
  json plates = json::array();
  for (const PlateFit& p : b.plates)
    plates.push_back({{"width_m", p.width_m}, {"n", json_number(p.n)}, {"n_se", json_number(p.n_se)},
                      {"k", json_number(p.k)}, {"k_se", json_number(p.k_se)}, {"fit_points", p.fit_points}});
  json shears = json::array();
  for (std::size_t i = 0; i < f.shears.size(); ++i)
    shears.push_back({{"normal_stress_Pa", f.shears[i].normal_stress_Pa},
                      {"tau_max_Pa", json_number(j.tau_max[i])},
                      {"tau_max_se_Pa", json_number(j.tau_max_se[i])},
                      {"samples", f.shears[i].displacement_m.size()}});
  json out = json::object();
  out["n"] = json_number(b.n);
  out["n_se"] = json_number(b.n_se);
  out["k_c"] = json_number(b.k_c);
  out["k_c_se"] = json_number(b.k_c_se);
  out["k_phi"] = json_number(b.k_phi);
  out["k_phi_se"] = json_number(b.k_phi_se);
  out["c"] = json_number(c.c);
  out["c_se"] = json_number(c.c_se);
  out["phi_deg"] = json_number(c.phi_deg);
  out["phi_se_deg"] = json_number(c.phi_se_deg);
  out["K"] = json_number(j.K);
  out["K_se"] = json_number(j.K_se);
  out["bekker"] = {{"points", b.points},
                   {"rms_log_residual", json_number(b.rms_log_residual)},
                   {"r2_log", json_number(b.r2_log)},
                   {"k", json_list(b.k)},
                   {"k_se", json_list(b.k_se)},
                   {"min_sinkage_m", json_number(f.options.min_sinkage_m)},
                   {"max_sinkage_m", json_number(f.options.max_sinkage_m)},
                   {"plates", plates}};
  out["janosi"] = {{"K", json_number(j.K)},
                   {"K_se", json_number(j.K_se)},
                   {"tau_max_Pa", json_list(j.tau_max)},
                   {"tau_max_se_Pa", json_list(j.tau_max_se)},
                   {"points", j.points},
                   {"rms_residual_Pa", json_number(j.rms_residual_Pa)},
                   {"on_bound", j.on_bound}};
  out["coulomb"] = {{"c", json_number(c.c)},
                    {"c_se", json_number(c.c_se)},
                    {"phi_deg", json_number(c.phi_deg)},
                    {"phi_se_deg", json_number(c.phi_se_deg)},
                    {"c_on_bound", c.c_on_bound},
                    {"c_free", json_number(c.c_free)},
                    {"c_free_se", json_number(c.c_free_se)},
                    {"phi_free_deg", json_number(c.phi_free_deg)},
                    {"phi_free_se_deg", json_number(c.phi_free_se_deg)},
                    {"rms_residual_Pa", json_number(c.rms_residual_Pa)}};
  out["shears"] = shears;
  out["plates_file"] = json_file(files.plates);
  out["shear_file"] = json_file(files.shear);
  out["soil_file"] = json_file(files.soil_file);
  out["plot"] = json_file(files.plot);
  return out.dump();
}

auto soil_toml(const SoilFit& f, const std::string& name, const std::string& source, double density_kg_m3) -> std::string {
  const BekkerFit& b = f.bekker;
  SoilFile file;
  file.name = name;
  file.source = source;
  file.density_kg_m3 = density_kg_m3;
  file.density_note = density_kg_m3 > 0.0 ? "(given)" : "(not measured: used only by the Reece law)";
  std::string widths;
  for (const PlateFit& p : b.plates)
    widths += fmt::format("{}b = {} m: n = {:.3f} +- {:.3f}, k = {:.4g} +- {:.2g} N/m^(n+2)", widths.empty() ? "" : "; ",
                          p.width_m, p.n, p.n_se, p.k, p.k_se);
  std::string stresses;
  for (std::size_t i = 0; i < f.shears.size(); ++i)
    stresses += fmt::format("{}sigma = {:.4g} Pa: tau_max = {:.4g} +- {:.2g} Pa", i ? "; " : "", f.shears[i].normal_stress_Pa,
                            f.janosi.tau_max[i], f.janosi.tau_max_se[i]);
  const CoulombFit& c = f.coulomb;
  const FitOptions& o = f.options;
  const std::string range = std::isfinite(o.max_sinkage_m) ? fmt::format("{} <= z <= {} m", o.min_sinkage_m, o.max_sinkage_m)
                            : o.min_sinkage_m > 0.0        ? fmt::format("z >= {} m", o.min_sinkage_m)
                                                           : std::string("every z > 0");
  file.header = {
      "Bekker-Wong-Janosi soil fitted to bevameter measurements (terra bevameter fit). SI units.",
      fmt::format("Plate sinkage over {}: {}.", range, widths),
      fmt::format("Joint fit p = (k_c/b + k_phi) z^n: {} samples, RMS of ln residuals {:.3f}, R^2(log) {:.4f}.", b.points,
                  b.rms_log_residual, b.r2_log),
      fmt::format("Shear box, Janosi tau = tau_max (1 - exp(-j/K)) with one K: {} samples, RMS residual {:.3g} Pa{}; {}.",
                  f.janosi.points, f.janosi.rms_residual_Pa, f.janosi.on_bound ? " (K ON ITS SEARCH BOUND)" : "", stresses),
      fmt::format("Mohr-Coulomb through the tau_max: RMS {:.3g} Pa{}.", c.rms_residual_Pa,
                  c.c_on_bound ? fmt::format(" (free intercept {:.4g} Pa < 0: held at 0)", c.c_free) : std::string{}),
  };
  return soil_toml(b, c, f.janosi, file);
}

auto to_text(const SoilFit& f, const JsonFiles& o) -> std::string {
  std::string out;
  const BekkerFit& b = f.bekker;
  const CoulombFit& c = f.coulomb;
  std::size_t samples = 0;
  for (const PlateCurve& p : f.plates) samples += p.sinkage_m.size();
  std::size_t shear_samples = 0;
  for (const ShearCurve& s : f.shears) shear_samples += s.displacement_m.size();
  out += fmt::format("# bevameter fit: {} ({} plates, {} samples), {} ({} normal stresses, {} samples)\n", o.plates, f.plates.size(),
             samples, o.shear, f.shears.size(), shear_samples);
  out += fmt::format("{:>12} {:>16} {:>22} {:>8}\n", "plate b [m]", "n (alone)", "k [N/m^(n+2)]", "fitted");
  for (const PlateFit& p : b.plates)
    out += fmt::format("{:>12} {:>7.4f} +- {:<6.4f} {:>11.5g} +- {:<8.2g} {:>8}\n", p.width_m, p.n, p.n_se, p.k, p.k_se, p.fit_points);
  out += fmt::format("{:>16} {:>24}\n", "sigma [Pa]", "tau_max [Pa]");
  for (std::size_t i = 0; i < f.shears.size(); ++i)
    out += fmt::format("{:>16.6g} {:>12.6g} +- {:.3g}\n", f.shears[i].normal_stress_Pa, f.janosi.tau_max[i], f.janosi.tau_max_se[i]);
  out += fmt::format("n     = {:.5g} +- {:.3g}\n", b.n, b.n_se);
  out += fmt::format("k_c   = {:.6g} +- {:.3g} N/m^(n+1)\n", b.k_c, b.k_c_se);
  out += fmt::format("k_phi = {:.6g} +- {:.3g} N/m^(n+2)   (RMS ln residual {:.3g}, R^2(log) {:.5f})\n", b.k_phi, b.k_phi_se,
             b.rms_log_residual, b.r2_log);
  if (c.c_on_bound) out += fmt::format("c     = 0 (held: the free intercept is {:.4g} Pa)\n", c.c_free);
  else out += fmt::format("c     = {:.6g} +- {:.3g} Pa\n", c.c, c.c_se);
  out += fmt::format("phi   = {:.4f} +- {:.3g} deg\n", c.phi_deg, c.phi_se_deg);
  out += fmt::format("K     = {:.5g} +- {:.3g} m{}   (RMS residual {:.3g} Pa)\n", f.janosi.K, f.janosi.K_se,
             f.janosi.on_bound ? " (on its search bound)" : "", f.janosi.rms_residual_Pa);
  if (!o.soil_file.empty()) out += fmt::format("wrote {}\n", o.soil_file);
  if (!o.plot.empty()) out += fmt::format("wrote {}\n", o.plot);
  return out;
}


auto fit_figure(const SoilFit& f) -> plot::Figure {
  plot::Panel pz{"pressure p [kPa]", {}};
  double z_hi = 0.0;
  for (const PlateCurve& c : f.plates)
    for (double z : c.sinkage_m) z_hi = std::max(z_hi, z);
  const double lo = f.options.min_sinkage_m;
  const double hi = std::min(f.options.max_sinkage_m, z_hi);
  for (std::size_t i = 0; i < f.plates.size(); ++i) {
    const PlateCurve& c = f.plates[i];
    const LawCurve law = bekker_curve(f.bekker, c.width_m, lo, hi);
    plot::add_measured_and_fit(pz, static_cast<int>(i), fmt::format("b {} m", c.width_m), c.sinkage_m, c.pressure_Pa,
                               "Bekker fit", law.x, law.y, 1e3, 1e-3);
  }
  plot::Panel tj{"shear stress tau [kPa]", {}};
  for (std::size_t i = 0; i < f.shears.size(); ++i) {
    const ShearCurve& c = f.shears[i];
    double j_hi = 0.0;
    for (double j : c.displacement_m) j_hi = std::max(j_hi, j);
    const LawCurve law = janosi_curve(f.janosi.tau_max[i], f.janosi.K, j_hi);
    plot::add_measured_and_fit(tj, static_cast<int>(i) + 2, fmt::format("{:.4g} kPa", 1e-3 * c.normal_stress_Pa),
                               c.displacement_m, c.shear_stress_Pa, "Janosi fit", law.x, law.y, 1e3, 1e-3);
  }
  return plot::bevameter_figure(fmt::format("n {:.3f}, k_c {:.4g}, k_phi {:.4g}; c {:.4g} Pa, phi {:.2f} deg, K {:.3g} mm", f.bekker.n,
                                            f.bekker.k_c, f.bekker.k_phi, f.coulomb.c, f.coulomb.phi_deg, 1e3 * f.janosi.K),
                                std::move(pz), std::move(tj));
}


}  // namespace terra::bevameter
