// The virtual bevameter (bevameter.hpp): its settings, the run store and the whole test, which
// runs the plate-sinkage and direct-shear experiments (bevameter_experiments.cpp) on the settled
// bed and fits them with terra::bevameter (terra/bevameter/fit.hpp).
#include "terra/dem/bevameter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <type_traits>

#include "common/hash.hpp"
#include "terra/dem/engine.hpp"
#include "terra/dem/detail/point_store.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"
#include "terra/runtime/store.hpp"
#include "terra/runtime/jobs.hpp"

#include "bevameter_detail.hpp"

namespace terra::dem {

using detail::report;
using detail::restored_engine;

namespace {

using clock_type = std::chrono::steady_clock;
using Matrix = std::vector<std::vector<double>>;

auto num(double v) -> std::string { return fmt::format("{}", v); }
auto finite_positive(double v) -> bool { return v > 0.0 && std::isfinite(v); }
void require(bool ok, std::string_view field, double value, std::string_view rule) {
  if (!ok) raise_field(field, num(value), rule);
}
auto seconds_since(clock_type::time_point t0) -> double {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}
auto nan() -> double { return std::numeric_limits<double>::quiet_NaN(); }

}  // namespace

// --- settings ----------------------------------------------------------------------------------------

auto BevameterSettings::smoke() -> BevameterSettings {
  BevameterSettings s;
  s.bed = SandBedSettings::smoke();
  s.plate_widths = {0.07, 0.11};  // 3.5 and 5.5 grain diameters (l = 2 b leaves 4 R to the side walls)
  s.max_sinkage = 0.03;
  s.fit_min_sinkage = 0.01;  // R
  s.normal_stresses = {3e3, 6e3, 12e3};
  s.shear_length = 0.11;  // 5.5 x 5 grain diameters: the three trays share one run of the 0.8 m bin
  s.shear_width = 0.10;
  s.grouser_height = 0.02;  // one grain diameter
  s.grouser_spacing = 0.035;
  s.wall_thickness = 0.0025;
  s.shear_travel = 0.03;
  return s;
}

auto BevameterSettings::default_scale() -> BevameterSettings {
  BevameterSettings s;
  s.bed = SandBedSettings::default_scale();
  return s;
}

auto BevameterSettings::paper_scale() -> BevameterSettings {
  BevameterSettings s;
  s.bed = SandBedSettings::paper_scale();
  s.fit_min_sinkage = 0.004;  // 2 R
  s.grouser_height = 0.008;  // two grain diameters
  s.grouser_spacing = 0.025;
  s.wall_thickness = 0.001;
  return s;
}

void validate(const BevameterSettings& s) {
  validate(s.bed);
  const SandBedSettings& b = s.bed;
  const double R = b.radius;
  require(s.plate_widths.size() >= 2, "plate widths", static_cast<double>(s.plate_widths.size()),
          "must hold at least two widths (k_c and k_phi come from their difference)");
  require(s.plate_aspect >= 1.0 && s.plate_aspect <= 20.0, "plate aspect", s.plate_aspect,
          "must satisfy 1 <= l/b <= 20 (b is the short side)");
  double wmin = std::numeric_limits<double>::infinity();
  double wmax = 0.0;
  for (double w : s.plate_widths) {
    require(finite_positive(w), "plate width", w, "must be > 0 (m)");
    require(w >= 4.0 * R, "plate width", w, fmt::format("must be >= 2 grain diameters ({} m)", 4.0 * R));
    require(5.0 * w <= b.length, "plate width", w,
            fmt::format("must be <= bin length / 5 ({} m: 2 b clear of the end walls)", 0.2 * b.length));
    const double l = s.plate_aspect * w;
    require(l <= b.width - 8.0 * R + 1e-9, "plate width", w,
            fmt::format("must leave 4 grain radii to the side walls: aspect x width <= {} m", b.width - 8.0 * R));
    wmin = std::min(wmin, w);
    wmax = std::max(wmax, w);
  }
  require(wmax >= 1.2 * wmin, "plate widths", wmax / wmin,
          "must span a ratio of at least 1.2 (largest / smallest)");
  require(finite_positive(s.sinkage_speed) && s.sinkage_speed <= 10.0, "sinkage speed", s.sinkage_speed,
          "must satisfy 0 < v <= 10 (m/s; quasi-static below about 0.1: see the max inertial number)");
  require(finite_positive(s.max_sinkage) && s.max_sinkage <= 0.5 * b.depth, "max sinkage", s.max_sinkage,
          fmt::format("must satisfy 0 < z <= half the bed depth ({} m)", 0.5 * b.depth));
  require(finite_positive(s.fit_min_sinkage) && s.fit_min_sinkage <= 0.5 * s.max_sinkage, "fit min sinkage",
          s.fit_min_sinkage, fmt::format("must satisfy 0 < z <= max sinkage / 2 ({} m)", 0.5 * s.max_sinkage));
  require(s.normal_stresses.size() >= 2, "normal stresses", static_cast<double>(s.normal_stresses.size()),
          "must hold at least two stresses (the Mohr-Coulomb line)");
  for (double v : s.normal_stresses) require(finite_positive(v) && v <= 1e7, "normal stress", v, "must satisfy 0 < sigma <= 1e7 (Pa)");
  require(finite_positive(s.shear_length), "shear length", s.shear_length, "must be > 0 (m)");
  require(finite_positive(s.shear_width) && s.shear_width <= b.width - 8.0 * R + 1e-9, "shear width", s.shear_width,
          fmt::format("must satisfy 0 < width <= bin width - 8 R ({} m)", b.width - 8.0 * R));
  require(finite_positive(s.shear_travel), "shear travel", s.shear_travel, "must be > 0 (m)");
  require(2.0 * s.shear_length + s.shear_travel <= b.length, "shear length", s.shear_length,
          fmt::format("must satisfy 2 length + travel <= bin length ({} m)", b.length));
  require(finite_positive(s.grouser_height) && s.grouser_height <= 0.25 * b.depth, "grouser height", s.grouser_height,
          fmt::format("must satisfy 0 < h <= a quarter of the bed depth ({} m)", 0.25 * b.depth));
  require(finite_positive(s.wall_thickness) && s.wall_thickness <= 0.1 * std::min(s.shear_width, s.shear_length),
          "wall thickness", s.wall_thickness, "must satisfy 0 < t <= shear width / 10 (m)");
  require(finite_positive(s.grouser_spacing) && s.grouser_spacing >= 4.0 * s.wall_thickness &&
              s.grouser_spacing <= s.shear_length,
          "grouser spacing", s.grouser_spacing, "must satisfy 4 x wall thickness <= spacing <= shear length (m)");
  require(finite_positive(s.shear_speed) && s.shear_speed <= 1.0, "shear speed", s.shear_speed,
          "must satisfy 0 < v <= 1 (m/s; quasi-static)");
  require(finite_positive(s.press_speed) && s.press_speed <= 1.0, "press speed", s.press_speed,
          "must satisfy 0 < v <= 1 (m/s)");
  require(finite_positive(s.load_speed) && s.load_speed <= s.press_speed, "load speed", s.load_speed,
          "must satisfy 0 < v <= press speed (m/s)");
  require(s.hold_time >= 0.0 && s.hold_time <= 10.0, "hold time", s.hold_time, "must satisfy 0 <= t <= 10 (s)");
  require(finite_positive(s.servo_time) && s.servo_time <= 1.0, "servo time", s.servo_time, "must satisfy 0 < t <= 1 (s)");
  require(finite_positive(s.servo_interval) && s.servo_interval <= 0.25 * s.servo_time, "servo interval",
          s.servo_interval, "must satisfy 0 < interval <= servo time / 4 (s)");
  require(s.threads >= 1 && s.threads <= 1024, "threads", s.threads, "must satisfy 1 <= threads <= 1024");
}

// --- fits ----------------------------------------------------------------------------------------------

auto fit_bekker(std::vector<SinkageCurve>& plates, double z_min, double z_max) -> BekkerFit {
  std::vector<bevameter::PlateCurve> curves;
  curves.reserve(plates.size());
  for (const SinkageCurve& c : plates) curves.push_back({c.width_m, c.sinkage_m, c.pressure_Pa});
  BekkerFit f = bevameter::fit_bekker(curves, z_min, z_max);
  for (std::size_t i = 0; i < plates.size(); ++i) {
    const bevameter::PlateFit& own = f.plates[i];
    plates[i].n = own.n;
    plates[i].n_se = own.n_se;
    plates[i].k = own.k;
    plates[i].k_se = own.k_se;
    plates[i].fit_points = own.fit_points;
  }
  return f;
}

auto fit_janosi(const std::vector<ShearCurve>& shears, const std::vector<double>* fixed_tau_max) -> JanosiFit {
  std::vector<bevameter::ShearCurve> curves;
  curves.reserve(shears.size());
  for (const ShearCurve& c : shears) curves.push_back({c.target_normal_stress_Pa, c.displacement_m, c.shear_stress_Pa});
  return bevameter::fit_janosi(curves, fixed_tau_max);
}

// --- the run store: each finished run's curves in a file of their own ---------------------------------

namespace {

// Every field of the curves, in one list for writing and reading (f(name, field&)).
template <class F>
void visit(SinkageCurve& c, F&& f) {
  f("width_m", c.width_m), f("length_m", c.length_m), f("speed_m_s", c.speed_m_s), f("x_m", c.x_m);
  f("sinkage_m", c.sinkage_m), f("pressure_Pa", c.pressure_Pa);
  f("max_inertial_number", c.max_inertial_number), f("run_particles", c.run_particles);
  f("simulated_s", c.simulated_s), f("steps", c.steps), f("wall_seconds", c.wall_seconds);
}
template <class F>
void visit(ShearCurve& c, F&& f) {
  f("target_normal_stress_Pa", c.target_normal_stress_Pa), f("x_m", c.x_m), f("normal_stress_Pa", c.normal_stress_Pa);
  f("displacement_m", c.displacement_m), f("shear_stress_Pa", c.shear_stress_Pa);
  f("normal_stress_series_Pa", c.normal_stress_series_Pa), f("rise_m", c.rise_m);
  f("peak_shear_stress_Pa", c.peak_shear_stress_Pa), f("peak_se_Pa", c.peak_se_Pa);
  f("peak_displacement_m", c.peak_displacement_m), f("bulldozing_fraction", c.bulldozing_fraction);
  f("side_fraction", c.side_fraction), f("embedment_m", c.embedment_m), f("inertial_number", c.inertial_number);
  f("run_particles", c.run_particles), f("simulated_s", c.simulated_s), f("steps", c.steps);
  f("wall_seconds", c.wall_seconds);
}

// One line per field: its name, then its values ({} prints the shortest text that reads back exactly).
template <class Curve>
void write_curve(std::string& out, const char* kind, Curve c) {
  out += fmt::format("curve {}\n", kind);
  visit(c, [&](const char* name, auto& v) {
    using T = std::decay_t<decltype(v)>;
    out += name;
    if constexpr (std::is_same_v<T, std::vector<double>>)
      for (double x : v) out += fmt::format(" {}", x);
    else
      out += fmt::format(" {}", v);
    out += '\n';
  });
}

// The next curve of a run file at `at`; false (with `why`) when the text is not one.
template <class Curve>
auto read_curve(const std::string& text, std::size_t& at, const char* kind, Curve& c, std::string& why) -> bool {
  auto line = [&](std::string& l) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) return false;
    l = text.substr(at, end - at);
    at = end + 1;
    return true;
  };
  std::string l;
  if (!line(l) || l != fmt::format("curve {}", kind)) {
    why = fmt::format("expected 'curve {}', found '{}'", kind, l.substr(0, 80));
    return false;
  }
  bool ok = true;
  visit(c, [&](const char* name, auto& v) {
    if (!ok) return;
    using T = std::decay_t<decltype(v)>;
    const std::string head = std::string(name);
    if (!line(l) || l.compare(0, head.size(), head) != 0 || (l.size() > head.size() && l[head.size()] != ' ')) {
      why = fmt::format("expected the field '{}', found '{}'", name, l.substr(0, 80));
      ok = false;
      return;
    }
    const char* p = l.c_str() + head.size();
    std::vector<double> values;
    while (*p == ' ') {
      char* end = nullptr;
      const double x = std::strtod(p + 1, &end);
      if (end == p + 1) break;
      // "nan", "inf", 1e999: never a finished run's value, but for the two fractions that the run
      // writes as NaN when the tray's body carried no load (run_shears)
      const bool may_be_nan = head == "bulldozing_fraction" || head == "side_fraction";
      if (!std::isfinite(x) && !(may_be_nan && std::isnan(x))) {
        why = fmt::format("field '{}': '{}' is not a finite number", name, std::string(p + 1, static_cast<const char*>(end)).substr(0, 40));
        ok = false;
        return;
      }
      values.push_back(x);
      p = end;
    }
    if (*p != '\0') {
      why = fmt::format("field '{}': not a list of numbers", name);
      ok = false;
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      v = std::move(values);
    } else if (values.size() != 1) {
      why = fmt::format("field '{}': {} values, must be one", name, values.size());
      ok = false;
    } else if constexpr (std::is_same_v<T, double>) {
      v = values[0];
    } else {
      if (!(values[0] >= 0.0 && values[0] < 1.8e19 && values[0] == std::floor(values[0]))) {
        why = fmt::format("field '{}': {} is not a count", name, values[0]);
        ok = false;
      } else {
        v = static_cast<T>(values[0]);
      }
    }
  });
  return ok;
}

// A stored run: the key line, `count` curves of `kind`, "end". Throws terra::error(bad_input)
// naming the file when it is another run's or not a run file.
template <class Curve>
void parse_run(const std::string& text, bool readable, const std::string& file, const std::string& key, std::size_t count,
               std::vector<Curve>& curves, const char* kind) {
  const std::string key_line = "# key: " + key + "\n";
  if (!readable || text.compare(0, key_line.size(), key_line) != 0)
    raise_field("bevameter run key", text.substr(0, std::min<std::size_t>(text.find('\n'), 200)),
                "must name this run's settings, bed and items (delete the file to rerun the run)", file);
  std::size_t at = key_line.size();
  std::string why;
  bool ok = true;
  for (std::size_t q = 0; q < count && ok; ++q) ok = read_curve(text, at, kind, curves.emplace_back(), why);
  if (ok && text.compare(at, std::string::npos, "end\n") != 0) ok = false, why = "expected 'end' after the curves";
  if (!ok) raise_field("bevameter run", why, "must be a run file written by terra (delete it to rerun the run)", file);
}

template <class Curve>
void read_run(const std::string& file, const std::string& key, std::size_t count, std::vector<Curve>& curves, const char* kind) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  parse_run(ss.str(), static_cast<bool>(in), file, key, count, curves, kind);
}

// Every setting the runs depend on (not the threads: a run is bit-identical for any count).
auto settings_key(const BevameterSettings& s, std::uint64_t seed) -> std::string {
  std::string widths, stresses;
  for (double w : s.plate_widths) widths += fmt::format(" {}", w);
  for (double v : s.normal_stresses) stresses += fmt::format(" {}", v);
  return fmt::format(
      "terra bevameter run v1; {}; plates{} aspect {} speed {} max {}; shear{} L {} B {} h {} spacing {} t {} speed {} "
      "travel {} press {} load {} hold {} servo {} every {}",
      bed_key(s.bed, seed), widths, s.plate_aspect, s.sinkage_speed, s.max_sinkage, stresses, s.shear_length,
      s.shear_width, s.grouser_height, s.grouser_spacing, s.wall_thickness, s.shear_speed, s.shear_travel,
      s.press_speed, s.load_speed, s.hold_time, s.servo_time, s.servo_interval);
}

// The run store: WORK/bevameter_<FNV-1a of the settings key>.runs, a runtime::ResultStore whose
// header is `# key: SETTINGS` and whose records are the finished runs, one a line: the run's items
// ("run of plates: b 0.07 v 0.01 at 0.4 ...", its key), then its text as format_run writes it
// after the key line, each line ending in "; " instead of a newline (no field holds ';').
auto run_items(const std::string& record) -> std::string { return record.substr(0, record.find(';')); }

// The record's text as format_run writes it (key line included), or "" when it is no record.
auto run_text(const std::string& settings, const std::string& record) -> std::string {
  const std::size_t semi = record.find("; ");
  if (semi == std::string::npos) return {};
  std::string text = "# key: " + settings + "; " + record.substr(0, semi) + "\n";
  for (std::size_t at = semi + 2; at < record.size();) {
    const std::size_t next = record.find("; ", at);
    text += record.substr(at, next == std::string::npos ? std::string::npos : next - at) + "\n";
    at = next == std::string::npos ? record.size() : next + 2;
  }
  return text;
}

// The record of a run's file text (format_run's, whose key is settings + "; " + items).
auto run_record(const std::string& items, const std::string& text) -> std::string {
  std::string record = items;
  for (std::size_t at = text.find('\n') + 1; at < text.size();) {
    const std::size_t next = text.find('\n', at);
    record += "; " + text.substr(at, next - at);
    at = next + 1;
  }
  return record;
}

// How many curves a run's record holds (each begins "; curve ").
auto curve_count(const std::string& record) -> std::size_t {
  std::size_t n = 0;
  for (std::size_t at = record.find("; curve "); at != std::string::npos; at = record.find("; curve ", at + 1)) ++n;
  return n;
}

auto run_format(const std::string& settings) -> runtime::StoreFormat {
  runtime::StoreFormat f;
  f.header = "# key: " + settings + "\n";
  f.check_header = [settings](const std::string& found, const std::string& path) {
    if (found != "# key: " + settings + "\n" && found != "# key: " + settings)
      raise_field("bevameter run key", runtime::shown(found.substr(0, found.find('\n'))),
                  "must name this test's settings and bed (delete the file to rerun the runs)", path);
  };
  f.read = [settings](const std::string& line, const runtime::StoreLine& at, std::string& key) -> std::string {
    key = run_items(line);
    const bool trays = key.rfind("run of trays:", 0) == 0;
    if (!trays && key.rfind("run of plates:", 0) != 0) return "not a bevameter run (it must begin 'run of trays:' or 'run of plates:')";
    const std::string where = fmt::format("{}:{}", at.path, at.line);
    const std::string full = settings + "; " + key;
    std::vector<ShearCurve> shears;
    std::vector<SinkageCurve> plates;
    if (trays) parse_run(run_text(settings, line), true, where, full, curve_count(line), shears, "shear");
    else parse_run(run_text(settings, line), true, where, full, curve_count(line), plates, "plate");
    return {};
  };
  return f;
}

// Mohr–Coulomb through the peak strengths, K with τ_max held at them (the model's
// τ_max = c + σ tan φ is the curve's plateau); the free-asymptote fit is the cross-check.
void fit_shear(BevameterResult& r) {
  std::vector<double> sigma;
  std::vector<double> peak;
  Matrix peak_cov(r.shears.size(), std::vector<double>(r.shears.size(), 0.0));
  for (std::size_t i = 0; i < r.shears.size(); ++i) {
    sigma.push_back(r.shears[i].normal_stress_Pa);
    peak.push_back(r.shears[i].peak_shear_stress_Pa);
    peak_cov[i][i] = r.shears[i].peak_se_Pa * r.shears[i].peak_se_Pa;
  }
  r.janosi = fit_janosi(r.shears, &peak);
  r.janosi_free = fit_janosi(r.shears, nullptr);
  for (std::size_t i = 0; i < r.shears.size(); ++i) {
    r.shears[i].tau_max_Pa = r.janosi_free.tau_max[i];
    r.shears[i].tau_max_se_Pa = r.janosi_free.tau_max_se[i];
  }
  r.coulomb = fit_coulomb(sigma, peak, peak_cov);
  r.coulomb_asymptote = fit_coulomb(sigma, r.janosi_free.tau_max, r.janosi_free.tau_max_cov);
}

}  // namespace

auto parse_plate_run(const std::string& text, const std::string& file, const std::string& key, std::size_t count)
    -> std::vector<SinkageCurve> {
  std::vector<SinkageCurve> curves;
  parse_run(text, true, file, key, count, curves, "plate");
  return curves;
}

auto parse_shear_run(const std::string& text, const std::string& file, const std::string& key, std::size_t count)
    -> std::vector<ShearCurve> {
  std::vector<ShearCurve> curves;
  parse_run(text, true, file, key, count, curves, "shear");
  return curves;
}

auto parse_run_store(const std::string& text, const std::string& file, const std::string& settings) -> runtime::StoreText {
  return runtime::parse_store_text(text, file, run_format(settings));
}

auto format_run(const std::string& key, const std::vector<ShearCurve>& shears, const std::vector<SinkageCurve>& plates)
    -> std::string {
  std::string text = "# key: " + key + "\n";
  for (const ShearCurve& c : shears) write_curve(text, "shear", c);
  for (const SinkageCurve& c : plates) write_curve(text, "plate", c);
  return text + "end\n";
}

// --- the whole test ------------------------------------------------------------------------------------

auto run_bevameter(const BevameterSettings& s, std::uint64_t seed, const std::string& checkpoint_path,
                   const BevameterProgress& progress, const std::string& run_store) -> BevameterResult {
  validate(s);
  const auto t0 = clock_type::now();
  BevameterResult r;
  r.settings = s;
  r.seed = seed;
  {
    SandBedSettings bs = s.bed;
    bs.threads = s.threads;
    r.bed = settle_bed(bs, seed, checkpoint_path, [&](std::string_view stage, double t) {
      report(progress, "bed", stage, t / bs.max_settle_time);
    });
    const Engine e = restored_engine(s, r.bed, 1);
    double mass = 0.0;
    for (double mi : e.particles().mass) mass += mi;
    // below the surface less half a radius (the surface is the grain tops; tests/dem/test_bin.cpp)
    r.bulk_density_kg_m3 = mass / (s.bed.length * s.bed.width * (r.bed.surface_z_m - 0.5 * s.bed.radius));
  }
  // The runs. Plates and trays are packed in order into runs along the bin: each item needs a
  // zone of the bin's length (a plate 5 b: 2 b clear of its neighbours or the end walls; a tray
  // 2 L + travel), a run holds the items whose zones fit the length, the spare length is shared
  // out between the zones and each item sits at its zone's centre. The half-speed plate has a run
  // of its own, at its full-speed twin's place (the same sand under it).
  struct Item {
    int kind;  // 0 plate, 1 tray, 2 half-speed plate
    std::size_t index;
    double zone;
  };
  std::size_t narrow = 0;
  for (std::size_t i = 1; i < s.plate_widths.size(); ++i)
    if (s.plate_widths[i] < s.plate_widths[narrow]) narrow = i;
  std::vector<Item> items;
  for (std::size_t i = 0; i < s.plate_widths.size(); ++i) items.push_back({0, i, 5.0 * s.plate_widths[i]});
  const std::size_t first_tray = items.size();
  if (s.shear)
    for (std::size_t i = 0; i < s.normal_stresses.size(); ++i)
      items.push_back({1, i, 2.0 * s.shear_length + s.shear_travel});
  const std::size_t packed = items.size();
  if (s.speed_check) items.push_back({2, narrow, 5.0 * s.plate_widths[narrow]});
  struct Job {
    std::vector<std::size_t> items;
    std::vector<double> x;
  };
  std::vector<Job> jobs;
  for (std::size_t k = 0; k < packed;) {
    Job j;
    double used = 0.0;
    const bool trays = k >= first_tray;
    while (k < packed && (k >= first_tray) == trays && (j.items.empty() || used + items[k].zone <= s.bed.length)) {
      used += items[k].zone;
      j.items.push_back(k++);
    }
    const double spare = (s.bed.length - used) / static_cast<double>(j.items.size());
    double x = 0.0;
    for (std::size_t q : j.items) {
      const double zone = items[q].zone + spare;
      j.x.push_back(x + 0.5 * zone);
      x += zone;
    }
    jobs.push_back(std::move(j));
  }
  if (s.speed_check) {
    double twin = 0.5 * s.bed.length;
    for (const Job& j : jobs)
      for (std::size_t q = 0; q < j.items.size(); ++q)
        if (items[j.items[q]].kind == 0 && items[j.items[q]].index == narrow) twin = j.x[q];
    jobs.push_back({{packed}, {twin}});
  }
  // The half-speed run (the longest) first: with two workers, it on one and the others on the other.
  std::vector<std::size_t> order;
  if (s.speed_check) order.push_back(jobs.size() - 1);
  for (std::size_t k = 0; k + (s.speed_check ? 1 : 0) < jobs.size(); ++k) order.push_back(k);
  r.plates.resize(s.plate_widths.size());
  r.shears.resize(s.shear ? s.normal_stresses.size() : 0);
  r.runs = jobs.size();
  const int inner = static_cast<int>(runtime::threads_per_job(static_cast<std::size_t>(s.threads), jobs.size()));
  std::atomic<std::size_t> from_store{0};
  const std::string settings = settings_key(s, seed);
  std::unique_ptr<runtime::ResultStore> store;
  if (!run_store.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(run_store, ec);
    if (!std::filesystem::is_directory(run_store, ec)) raise_field("run store", run_store, "must be a directory that can be created");
    store = std::make_unique<runtime::ResultStore>(
        (std::filesystem::path(run_store) / fmt::format("bevameter_{:016x}.runs", hash::fnv1a(settings))).string(),
        run_format(settings));
  }
  runtime::for_each_parallel(order.size(), static_cast<std::size_t>(s.threads), [&](std::size_t o) {
    const Job& j = jobs[order[o]];
    // The run's record in the store: its key names the run's items (the store's, the settings and the bed).
    const bool trays = items[j.items[0]].kind == 1;
    std::string run = trays ? "run of trays:" : "run of plates:";
    for (std::size_t q = 0; q < j.items.size(); ++q) {
      const Item& it = items[j.items[q]];
      run += trays ? fmt::format(" sigma {} at {}", s.normal_stresses[it.index], j.x[q])
                   : fmt::format(" b {} v {} at {}", s.plate_widths[it.index],
                                 it.kind == 2 ? 0.5 * s.sinkage_speed : s.sinkage_speed, j.x[q]);
    }
    const std::string key = settings + "; " + run;
    // Where an earlier version kept the run: a file of its own, read back (and moved into the store).
    const std::string legacy =
        run_store.empty() ? std::string{}
                          : (std::filesystem::path(run_store) / fmt::format("bevameter_{:016x}.run", hash::fnv1a(key))).string();
    std::vector<ShearCurve> shear_curves;
    std::vector<SinkageCurve> plate_curves;
    bool stored = false;
    if (const std::optional<std::string> record = store ? store->find(run) : std::nullopt) {
      if (trays) parse_run(run_text(settings, *record), true, store->path(), key, j.items.size(), shear_curves, "shear");
      else parse_run(run_text(settings, *record), true, store->path(), key, j.items.size(), plate_curves, "plate");
      stored = true;
    } else if (store && std::filesystem::exists(legacy)) {
      if (trays) read_run(legacy, key, j.items.size(), shear_curves, "shear");
      else read_run(legacy, key, j.items.size(), plate_curves, "plate");
      store->append(run_record(run, format_run(key, shear_curves, plate_curves)));
      stored = true;
    } else if (trays) {
      std::vector<ShearSpec> specs;
      for (std::size_t q = 0; q < j.items.size(); ++q) specs.push_back({s.normal_stresses[items[j.items[q]].index], j.x[q]});
      shear_curves = run_shears(s, r.bed, specs, inner, progress);
    } else {
      std::vector<PlateSpec> specs;
      for (std::size_t q = 0; q < j.items.size(); ++q) {
        const Item& it = items[j.items[q]];
        specs.push_back({s.plate_widths[it.index], it.kind == 2 ? 0.5 * s.sinkage_speed : s.sinkage_speed, j.x[q]});
      }
      plate_curves = run_plates(s, r.bed, specs, inner, progress);
    }
    if (!stored && store) store->append(run_record(run, format_run(key, shear_curves, plate_curves)));
    if (stored) {
      ++from_store;
      report(progress, trays ? "trays" : "plates", "from the run store", 1.0);
    }
    for (std::size_t q = 0; q < j.items.size(); ++q) {
      const Item& it = items[j.items[q]];
      if (trays) r.shears[it.index] = std::move(shear_curves[q]);
      else if (it.kind == 2) r.half_speed = std::move(plate_curves[q]);
      else r.plates[it.index] = std::move(plate_curves[q]);
    }
  });
  r.runs_from_store = from_store.load();

  r.bekker = fit_bekker(r.plates, s.fit_min_sinkage, s.max_sinkage);
  if (s.shear) fit_shear(r);
  if (s.speed_check) {
    r.speed_checked = true;
    const SinkageCurve& full = r.plates[narrow];
    double sum = 0.0;
    double sum2 = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < r.half_speed.sinkage_m.size(); ++k) {
      const double z = r.half_speed.sinkage_m[k];
      if (z < s.fit_min_sinkage || z > s.max_sinkage) continue;
      const auto it = std::find_if(full.sinkage_m.begin(), full.sinkage_m.end(),
                                   [&](double zz) { return std::abs(zz - z) < 1e-3 * s.bed.radius; });
      if (it == full.sinkage_m.end()) continue;
      const double pf = full.pressure_Pa[static_cast<std::size_t>(it - full.sinkage_m.begin())];
      if (!(pf > 0.0)) continue;
      const double d = r.half_speed.pressure_Pa[k] / pf - 1.0;
      sum += d;
      sum2 += d * d;
      ++n;
    }
    r.speed_check_mean_change = n > 0 ? sum / static_cast<double>(n) : nan();
    r.speed_check_rms_change = n > 0 ? std::sqrt(sum2 / static_cast<double>(n)) : nan();
  }
  r.wall_seconds = seconds_since(t0);
  return r;
}

}  // namespace terra::dem
