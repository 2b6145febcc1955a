// The `terra` Python module (pybind11): models from files, TOML text or keyword arguments; solve;
// a vectorised sweep over numpy arrays that releases the GIL; exact derivatives from the AutoDiff
// path; diagnose and synth. terra::error becomes ValueError with the CLI's message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/toml.hpp"
#include "terra/io/state_columns.hpp"
#include "terra/diagnose/data.hpp"
#include "terra/diagnose/batch.hpp"
#include "terra/diagnose/diagnose.hpp"
#include "terra/diagnose/parameters.hpp"
#include "terra/diagnose/report.hpp"
#include "terra/diagnose/synth.hpp"
#include "terra/dynamics/cases.hpp"
#include "terra/autodiff.hpp"
#include "terra/bevameter/data.hpp"
#include "terra/bekker/equilibrium.hpp"
#include "terra/bekker/sweep.hpp"
#include "terra/io/compare.hpp"
#include "terra/core/error.hpp"
#include "terra/io/model_file.hpp"
#include "terra/runtime/durable.hpp"
#include "terra/validate.hpp"

namespace py = pybind11;
using namespace terra;

namespace {

// The CLI's JSON keys (MODEL.md §10, io::state_columns), then load_check_N and iterations.
const std::vector<std::string> state_keys = [] {
  std::vector<std::string> k(io::state_columns.begin(), io::state_columns.end());
  k.emplace_back("load_check_N");
  return k;
}();

constexpr std::size_t state_count = io::state_columns.size() + 1;
auto values(const WheelState<double>& s, SlipConvention c = SlipConvention::terra) -> std::array<double, state_count> {
  std::array<double, state_count> v{};
  const auto cols = io::state_values(s, c);
  std::copy(cols.begin(), cols.end(), v.begin());
  v.back() = s.load_check;
  return v;
}

// "terra" or "skid" (MODEL.md §1), else ValueError naming the keyword.
auto convention_of(const std::string& c) -> SlipConvention {
  const auto v = parse_slip_convention(c);
  if (!v) raise_field("slip_convention", c, "must be \"terra\" (i = 1 - v/(omega r)) or \"skid\" ((omega r - v)/max(v, omega r))");
  return *v;
}

auto state_dict(const WheelState<double>& s, SlipConvention c = SlipConvention::terra) -> py::dict {
  py::dict d;
  const auto v = values(s, c);
  for (std::size_t k = 0; k < state_keys.size(); ++k) {
    if (state_keys[k] == "efficiency" && !s.has_efficiency) {
      d[py::str(state_keys[k])] = py::none();
    } else {
      d[py::str(state_keys[k])] = v[k];
    }
  }
  d["iterations"] = s.iterations;
  d["slip_convention"] = to_string(c);
  return d;
}

// A TOML value for a Python scalar.
auto toml_value(const py::handle& v, const std::string& key) -> std::string {
  if (py::isinstance<py::bool_>(v)) raise(errc::bad_input, "keyword " + key + ": must be a number or a string");
  if (py::isinstance<py::str>(v)) {
    std::string s = "\"";
    for (const char ch : v.cast<std::string>()) {
      if (ch == '"' || ch == '\\') s += '\\';
      s += ch;
    }
    return s + "\"";
  }
  if (py::isinstance<py::int_>(v)) return std::to_string(v.cast<long long>());
  if (py::isinstance<py::float_>(v)) {
    std::string s = toml_text::toml_float(v.cast<double>());  // a TOML float, not an integer
    if (s == "nan" || s == "-nan") s = "nan";
    return s;
  }
  raise(errc::bad_input, "keyword " + key + ": must be a number or a string");
}

// Each row of S's table as name: file value, after what `d` holds.
template <class S>
auto table_dict(const S& s, py::dict d = {}) -> py::dict {
  for (const auto& f : field_rows<S>) d[f.name()] = f.to_file(s.*f.member);
  return d;
}

class PyModel {
 public:
  explicit PyModel(io::ModelSpec spec) : spec_(std::move(spec)) {}

  static auto from_files(const std::vector<std::string>& paths, const std::vector<std::string>& set) -> PyModel {
    return PyModel(io::load_model(paths, set));
  }
  static auto from_toml(const std::string& text, const std::string& name) -> PyModel {
    return PyModel(io::parse_model(text, name));
  }
  // Tables as dicts, written as TOML and read by the same reader as files (same keys, same rules).
  static auto from_tables(const py::dict& soil, const py::dict& wheel, const py::object& tread,
                          const py::object& contact, const py::object& effects) -> PyModel {
    std::string t;
    auto table = [&](const char* name, const py::handle& d) {
      t += std::string("[") + name + "]\n";
      for (const auto& [k, v] : d.cast<py::dict>()) {
        const std::string key = py::str(k);
        t += key + " = " + toml_value(v, std::string(name) + "." + key) + "\n";
      }
    };
    table("soil", soil);
    table("wheel", wheel);
    if (!tread.is_none()) table("wheel.tread", tread);
    if (!contact.is_none()) table("contact", contact);
    if (!effects.is_none()) table("effects", effects);
    return PyModel(io::parse_model(t, "keyword arguments"));
  }

  [[nodiscard]] auto solve(double load, double slip, double theta1_guess, const std::string& convention) const
      -> py::dict {
    const SlipConvention c = convention_of(convention);
    const Slip sl = Slip::from(c, slip);
    spec_.check_operating_point(load, sl);
    bekker::SolveOptions o;
    o.theta1_guess = theta1_guess;
    const bekker::Solution<double> sol = bekker::solve_status(bekker::at_slip(spec_.model, sl), load, o);
    bekker::throw_if_failed(sol, load, sl.i);
    return state_dict(sol.state, c);
  }

  // Broadcast load and slip; each point warm-started from the previous one at the same load.
  // Points that cannot be solved (buried) are NaN with ok = False; invalid inputs raise.
  [[nodiscard]] auto sweep(const py::array_t<double, py::array::forcecast>& load,
                           const py::array_t<double, py::array::forcecast>& slip, const std::string& convention) const
      -> py::dict {
    const SlipConvention conv = convention_of(convention);
    py::module_ np = py::module_::import("numpy");
    py::tuple b = np.attr("broadcast_arrays")(load, slip);
    const py::array_t<double, py::array::c_style | py::array::forcecast> L(b[0]);
    const py::array_t<double, py::array::c_style | py::array::forcecast> S(b[1]);
    const auto n = static_cast<std::size_t>(L.size());
    const double* lp = L.data();
    const double* sp = S.data();
    for (std::size_t k = 0; k < n; ++k) spec_.check_operating_point(lp[k], Slip::from(conv, sp[k]));
    std::vector<py::array_t<double>> out;
    std::vector<double*> ptr;
    for (std::size_t k = 0; k < state_keys.size(); ++k) {
      out.emplace_back(std::vector<py::ssize_t>(L.shape(), L.shape() + L.ndim()));
      ptr.push_back(out.back().mutable_data());
    }
    py::array_t<bool> ok(std::vector<py::ssize_t>(L.shape(), L.shape() + L.ndim()));
    bool* okp = ok.mutable_data();
    {
      py::gil_scoped_release release;
      bekker::sweep(
          spec_.model, n, [&](std::size_t k) { return lp[k]; }, [&](std::size_t k) { return Slip::from(conv, sp[k]); },
          [&](std::size_t k, const bekker::Solution<double>& sol) {
            okp[k] = sol.status == bekker::SolveStatus::ok;
            if (okp[k]) {
              const auto v = values(sol.state, conv);
              for (std::size_t c = 0; c < v.size(); ++c) ptr[c][k] = v[c];
            } else {
              for (std::size_t c = 0; c < state_keys.size(); ++c) ptr[c][k] = std::nan("");
              ptr[0][k] = sp[k];
              ptr[1][k] = lp[k];
            }
          });
    }
    py::dict d;
    for (std::size_t k = 0; k < state_keys.size(); ++k) d[py::str(state_keys[k])] = out[k];
    d["ok"] = ok;
    d["slip_convention"] = to_string(conv);
    return d;
  }

  // A DEM sweep (terra dem sweep's sweep.csv) beside this model, as `terra compare` for one tire.
  [[nodiscard]] auto compare(const std::string& dem_csv, double load) const -> py::dict {
    const std::vector<io::SweepPoint> dem = io::read_sweep_csv(dem_csv);
    io::ModelAtPoints m;
    {
      py::gil_scoped_release release;
      m = io::model_at_points(spec_, dem, load);
    }
    static constexpr std::array<const char*, 3> names{"drawbar_pull_N", "torque_Nm", "sinkage_m"};
    py::list points;
    for (std::size_t k = 0; k < dem.size(); ++k) {
      const WheelState<double>& s = m.states[k];
      const std::array<double, 3> model{s.drawbar_pull, s.torque, s.sinkage};
      py::dict row;
      row["slip"] = dem[k].slip;
      for (std::size_t q = 0; q < names.size(); ++q) {
        row[py::str(std::string("dem_") + names[q])] = dem[k].channel(static_cast<int>(q));
        row[py::str(std::string("dem_") + names[q] + "_sd")] = dem[k].channel_sd(static_cast<int>(q));
        row[py::str(std::string("model_") + names[q])] = model[q];
      }
      points.append(row);
    }
    py::dict d;
    d["load_N"] = load;
    d["model"] = spec_.description();
    d["points"] = points;
    d["failed"] = m.failed;
    return d;
  }

  // d(output)/d(variable) at (load, slip), exact: AutoDiff through the theta1 root.
  // d/ds in the skid convention is d/di di/ds (di/ds = 1 / (1 + s)² when braking); at the locked
  // wheel terra's i is −∞ and the slip derivative is not defined there.
  [[nodiscard]] auto derivatives(double load, double slip, const std::vector<std::string>& wrt,
                                 const std::string& convention) const -> py::dict {
    constexpr int N = 8;
    if (wrt.empty() || wrt.size() > static_cast<std::size_t>(N))
      raise(errc::bad_input, "wrt: name 1 to 8 variables (load, slip or model parameters such as soil.k_phi)");
    const SlipConvention c = convention_of(convention);
    const Slip sl = Slip::from(c, slip);
    spec_.check_operating_point(load, sl);
    if (sl.locked() && std::find(wrt.begin(), wrt.end(), "slip") != wrt.end())
      raise_field("wrt", "slip", "the slip derivative is not defined at the locked wheel (terra's i = -inf)");
    const double di_dslip = c == SlipConvention::skid && sl.s < 0.0 ? 1.0 / ((1.0 + sl.s) * (1.0 + sl.s)) : 1.0;
    using G = Gradient<N>;
    Model<G> m = to_gradient<N>(spec_.model);
    G L = constant<N>(load);
    G S = constant<N>(sl.i);
    for (std::size_t k = 0; k < wrt.size(); ++k) {
      const auto slot = static_cast<Eigen::Index>(k);
      if (wrt[k] == "load" || wrt[k] == "load_N") {
        L.derivatives()[slot] = 1.0;
      } else if (wrt[k] == "slip") {
        S.derivatives()[slot] = di_dslip;
      } else if (const auto p = diagnose::find_parameter(wrt[k])) {
        G& f = diagnose::field(m, *p);
        f.derivatives()[slot] = diagnose::info(*p).to_model;  // per unit of the file's value (deg for angles)
      } else {
        raise_field("wrt", wrt[k], "must be load, slip or a model parameter (soil.n, soil.k_phi, contact.a, "
                                   "effects.slip_sinkage, ...)");
      }
    }
    const WheelState<G> s = sl.locked() ? bekker::solve(m, L, sl) : bekker::solve(m, L, S);
    const std::vector<std::pair<const char*, const G*>> outs{
        {"theta1_rad", &s.theta1},       {"sinkage_m", &s.sinkage},   {"drawbar_pull_N", &s.drawbar_pull},
        {"torque_Nm", &s.torque},        {"thrust_N", &s.thrust},     {"resistance_N", &s.resistance},
        {"dp_over_w", &s.dp_over_w}};
    py::dict d;
    for (const auto& [name, g] : outs) {
      py::dict row;
      for (std::size_t k = 0; k < wrt.size(); ++k) row[py::str(wrt[k])] = g->derivatives()[static_cast<Eigen::Index>(k)];
      d[py::str(name)] = row;
    }
    return d;
  }

  [[nodiscard]] auto to_toml() const -> std::string { return io::to_toml(spec_); }
  // The model's fields by table, keyed by their names in the model file (degrees for the angle).
  [[nodiscard]] auto params() const -> py::dict {
    const Model<double>& m = spec_.model;
    py::dict soil;
    soil["pressure_law"] = m.soil.pressure_law == PressureLaw::reece ? "reece" : "bekker";
    py::dict d;
    d["soil"] = table_dict(m.soil, soil);
    d["wheel"] = table_dict(m.wheel);
    py::dict contact;
    contact["braked_shear"] = to_string(m.contact.braked_shear);
    d["contact"] = table_dict(m.contact, contact);
    d["effects"] = table_dict(m.effects);
    return d;
  }
  [[nodiscard]] auto describe() const -> std::string {
    return spec_.info.wheel_name.empty() ? "terra.Model" : spec_.info.wheel_name + " on " + spec_.info.soil_name;
  }
  [[nodiscard]] auto spec() const -> const io::ModelSpec& { return spec_; }

 private:
  io::ModelSpec spec_;
};

// The options of diagnose and diagnose_batch (the CLI's --fit, --alpha, ... by their Python names).
auto diagnose_options(const std::vector<std::string>& fit, double alpha, double min_gain, int max_steps, int folds,
                      const std::map<std::string, double>& sigma) -> diagnose::DiagnoseOptions {
  diagnose::DiagnoseRequest r{fit, alpha, min_gain, max_steps, folds, {}};
  for (const auto& kv : sigma) r.sigma.emplace_back(kv);
  return diagnose::diagnose_options(r);
}

auto run_diagnose(const PyModel& m, const std::optional<std::string>& data, const std::optional<std::string>& data_text,
                  const std::vector<std::string>& fit, double alpha, double min_gain, int max_steps, int folds,
                  const std::map<std::string, double>& sigma, const std::optional<double>& speed,
                  const std::optional<std::string>& slip_convention) -> py::object {
  if (data.has_value() == data_text.has_value())
    raise(errc::bad_input, "diagnose: give exactly one of data (a CSV path) and data_text (CSV text)");
  std::string json;
  {
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<SlipConvention> conv;
    if (slip_convention) conv = convention_of(*slip_convention);
    diagnose::Dataset d = data ? diagnose::read_dataset(*data, conv) : diagnose::parse_dataset(*data_text, "<data_text>", conv);
    if (speed) d = diagnose::with_speed(std::move(d), *speed, "speed");
    const diagnose::DiagnoseOptions o = diagnose_options(fit, alpha, min_gain, max_steps, folds, sigma);
    const diagnose::Diagnosis dg = diagnose::diagnose(m.spec().model, d, o);
    json = diagnose::to_json(dg, d, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return py::module_::import("json").attr("loads")(json);
}

// terra bevameter fit: the soil of a bevameter's plate sinkage and shear-box CSVs (paths or text);
// the soil file written to `out` when given. The dict of `terra bevameter fit --json`.
auto run_bevameter_fit(const std::optional<std::string>& plates, const std::optional<std::string>& shear,
                       const std::optional<std::string>& plates_text, const std::optional<std::string>& shear_text,
                       const std::optional<std::string>& out, double min_sinkage, double max_sinkage, double density,
                       const std::optional<std::string>& name) -> py::object {
  if (plates.has_value() == plates_text.has_value())
    raise(errc::bad_input, "bevameter_fit: give exactly one of plates (a CSV path) and plates_text (CSV text)");
  if (shear.has_value() == shear_text.has_value())
    raise(errc::bad_input, "bevameter_fit: give exactly one of shear (a CSV path) and shear_text (CSV text)");
  if (!(density >= 0.0 && std::isfinite(density)))
    raise_field("density", fmt::format("{}", density), "must be a finite number >= 0 (kg/m^3; 0: not measured)");
  std::string json;
  {
    py::gil_scoped_release release;
    bevameter::FitOptions o;
    o.min_sinkage_m = min_sinkage;
    o.max_sinkage_m = max_sinkage;
    bevameter::validate(o);
    const bevameter::SoilFit f =
        bevameter::fit_soil(plates ? bevameter::read_plate_csv(*plates) : bevameter::parse_plate_csv(*plates_text, "<plates_text>"),
                            shear ? bevameter::read_shear_csv(*shear) : bevameter::parse_shear_csv(*shear_text, "<shear_text>"), o);
    if (out) {
      const std::string source = fmt::format("terra.bevameter_fit(plates={}, shear={})", plates.value_or("<text>"),
                                             shear.value_or("<text>"));
      runtime::write_durably(*out, bevameter::soil_toml(f, name.value_or("bevameter soil"), source, density));
    }
    json = bevameter::to_json(f, {plates.value_or(""), shear.value_or(""), out.value_or(""), ""});
  }
  return py::module_::import("json").attr("loads")(json);
}

// terra diagnose --batch: every file diagnosed into `batch` (resumed when rerun); the summary.
auto run_diagnose_batch(const PyModel& m, const std::vector<std::string>& data, const std::string& batch,
                        const std::vector<std::string>& fit, double alpha, double min_gain, int max_steps, int folds,
                        const std::map<std::string, double>& sigma, const std::optional<double>& speed) -> py::dict {
  if (data.empty()) raise_field("data", "[]", "needs at least one data file");
  diagnose::BatchResult r;
  {
    py::gil_scoped_release release;
    diagnose::BatchSpec b;
    b.model = m.spec();
    b.options = diagnose_options(fit, alpha, min_gain, max_steps, folds, sigma);
    std::string fits, sigmas;
    for (const std::string& f : fit) fits += (fits.empty() ? "" : ",") + f;
    for (const auto& [name, value] : sigma) sigmas += fmt::format("{}{}={}", sigmas.empty() ? "" : ",", name, value);
    b.settings = {{"fit", fits},
                  {"alpha", fmt::format("{}", alpha)},
                  {"min_gain", fmt::format("{}", min_gain)},
                  {"max_steps", fmt::format("{}", max_steps)},
                  {"sigma", sigmas},
                  {"speed", speed ? fmt::format("{}", *speed) : std::string()},
                  {"folds", fmt::format("{}", folds)},
                  {"slip_convention", ""}};
    b.dir = batch;
    for (const std::string& path : data) {
      const std::string text = runtime::read_text(path);
      diagnose::Dataset d = diagnose::parse_dataset(text, path);
      if (speed) d = diagnose::with_speed(std::move(d), *speed, "speed");
      b.files.push_back({path, diagnose::batch_file_name(path, text), std::move(d)});
    }
    r = diagnose::run_batch(b);
  }
  py::dict d;
  d["rows"] = r.rows;
  d["results"] = r.results;
  d["resumed"] = r.resumed;
  d["summary"] = r.summary;
  d["columns"] = std::string(diagnose::batch_columns);
  return d;
}

// One field of a vehicle run's samples as a numpy array.
template <class Sample, class Get>
auto sample_column(const std::vector<Sample>& samples, Get get) -> py::array_t<double> {
  py::array_t<double> a(static_cast<py::ssize_t>(samples.size()));
  double* p = a.mutable_data();
  for (std::size_t i = 0; i < samples.size(); ++i) p[i] = get(samples[i]);
  return a;
}

// terra brake's cases (terra/dynamics/braking.hpp): the summary and the samples as numpy arrays.
auto run_brake(const PyModel& m, const std::string& which, double v0, double mass, double inertia, double load,
               double brake_torque, double ramp, double target_skid, double kp, double ki, double cutoff, double dt,
               double max_time) -> py::dict {
  dynamics::BrakeSettings s;
  s.vehicle.v0 = v0;
  s.vehicle.mass = mass;
  s.vehicle.inertia = inertia;
  s.vehicle.load = load;
  s.step.t_max = s.ramp.t_max = s.abs.t_max = brake_torque;
  s.ramp.ramp_time = ramp;
  s.abs.target_skid = target_skid;
  s.abs.kp = kp;
  s.abs.ki = ki;
  s.abs.cutoff_speed = cutoff;
  s.options.dt = dt;
  s.options.max_time = max_time;
  const std::vector<std::size_t> k = dynamics::parse_cases(which, dynamics::brake_case_names);
  if (k.size() != 1) raise_field("case", which, "must be one of step, ramp, abs");
  dynamics::BrakeRun r;
  {
    py::gil_scoped_release release;
    r = dynamics::run_brake_case(m.spec().model, s, static_cast<dynamics::BrakeCaseKind>(k.front()));
  }
  const auto column = [&r](auto get) { return sample_column(r.samples, get); };
  py::dict samples;
  samples["time_s"] = column([](const dynamics::BrakeSample& q) { return q.t; });
  samples["speed_mps"] = column([](const dynamics::BrakeSample& q) { return q.v; });
  samples["wheel_speed_radps"] = column([](const dynamics::BrakeSample& q) { return q.omega; });
  samples["distance_m"] = column([](const dynamics::BrakeSample& q) { return q.x; });
  samples["skid"] = column([](const dynamics::BrakeSample& q) { return q.skid; });
  samples["drawbar_pull_N"] = column([](const dynamics::BrakeSample& q) { return q.drawbar_pull; });
  samples["soil_torque_Nm"] = column([](const dynamics::BrakeSample& q) { return q.soil_torque; });
  samples["brake_torque_Nm"] = column([](const dynamics::BrakeSample& q) { return q.brake_torque; });
  samples["sinkage_m"] = column([](const dynamics::BrakeSample& q) { return q.sinkage; });
  samples["locked"] = column([](const dynamics::BrakeSample& q) { return q.locked ? 1.0 : 0.0; });
  py::dict d;
  d["case"] = which;
  d["stopped"] = r.summary.stopped;
  d["stopping_distance_m"] = r.summary.stopping_distance;
  d["stopping_time_s"] = r.summary.stopping_time;
  d["peak_deceleration_mps2"] = r.summary.peak_deceleration;
  d["peak_sinkage_m"] = r.summary.peak_sinkage;
  d["final_sinkage_m"] = r.summary.final_sinkage;
  d["lock_time_s"] = r.summary.lock_time >= 0.0 ? py::object(py::float_(r.summary.lock_time)) : py::object(py::none());
  d["slip_convention"] = "skid";
  d["samples"] = samples;
  return d;
}

// terra launch's cases (terra/dynamics/cases.hpp): the summary and the samples as numpy arrays.
auto run_launch(const PyModel& m, const std::string& which, double mass, double inertia, double load, double torque, double ramp,
                const std::optional<double>& ramp_from, double target_slip, double kp, double ki, double v0, double power,
                double duration, double dt_out, const std::string& slip_convention) -> py::dict {
  const SlipConvention conv = convention_of(slip_convention);
  dynamics::LaunchSettings s;
  s.vehicle.mass = mass;
  s.vehicle.inertia = inertia;
  s.vehicle.load = load;
  s.vehicle.v0 = v0;
  s.vehicle.motor_power = power;
  s.torque = torque;
  s.ramp = ramp;
  s.ramp_from = ramp_from;
  s.target_slip = target_slip;
  s.kp = kp;
  s.ki = ki;
  s.integration.duration = duration;
  s.integration.dt_out = dt_out;
  const std::vector<std::size_t> k = dynamics::parse_cases(which, dynamics::launch_case_names);
  if (k.size() != 1) raise_field("case", which, "must be one of step, ramp, controller");
  dynamics::LaunchRuns runs;
  {
    py::gil_scoped_release release;
    runs = dynamics::run_launch_cases(m.spec().model, s, {static_cast<dynamics::LaunchCaseKind>(k.front())});
  }
  if (!runs.failures.empty()) raise(*runs.failure_code, dynamics::failure_message(runs, 1));
  const std::vector<dynamics::Sample>& q = runs.runs.front().samples;
  const auto column = [&q](auto get) { return sample_column(q, get); };
  const auto slip = [conv](const dynamics::Sample& x) { return conv == SlipConvention::skid ? skid_from_terra(x.slip) : x.slip; };
  py::dict samples;
  samples["time_s"] = column([](const dynamics::Sample& x) { return x.t; });
  samples["speed_mps"] = column([](const dynamics::Sample& x) { return x.v; });
  samples["wheel_speed_radps"] = column([](const dynamics::Sample& x) { return x.omega; });
  samples["distance_m"] = column([](const dynamics::Sample& x) { return x.x; });
  samples["slip"] = column(slip);
  samples["drawbar_pull_N"] = column([](const dynamics::Sample& x) { return x.drawbar_pull; });
  samples["soil_torque_Nm"] = column([](const dynamics::Sample& x) { return x.soil_torque; });
  samples["motor_torque_Nm"] = column([](const dynamics::Sample& x) { return x.motor_torque; });
  samples["sinkage_m"] = column([](const dynamics::Sample& x) { return x.sinkage; });
  double peak = -1.0;
  for (const dynamics::Sample& x : q) peak = std::max(peak, slip(x));
  py::dict d;
  d["case"] = which;
  d["load_N"] = runs.load;
  d["ramp_from_Nm"] = runs.ramp_from;
  d["peak_slip"] = peak;
  d["final_speed_mps"] = q.back().v;
  d["distance_m"] = q.back().x;
  d["final_wheel_speed_radps"] = q.back().omega;
  d["slip_convention"] = to_string(conv);
  d["samples"] = samples;
  return d;
}

auto run_synth(const PyModel& m, const std::vector<double>& loads, const std::vector<double>& slips,
               const std::vector<std::string>& channels, double noise, std::uint64_t seed, double missing,
               bool write_sigma, const std::vector<double>& speeds, const std::string& slip_convention, int replicates,
               double load_scatter) -> std::string {
  diagnose::SynthOptions o;
  o.convention = convention_of(slip_convention);
  o.replicates = replicates;
  o.load_scatter = load_scatter;
  o.loads = loads;
  o.slips = slips;
  o.noise = noise;
  o.seed = seed;
  o.missing = missing;
  o.write_sigma = write_sigma;
  o.speeds = speeds;
  o.channels = diagnose::parse_channels(channels, "channels");
  return diagnose::to_csv(diagnose::synthesize(m.spec().model, o));
}

// The bundled model files of Model.default(): the source tree's models/ for the build tree
// (build/python/terra), the package's own terra/models once installed (set by terra/__init__.py).
// Read and written with the GIL held.
std::string models_dir = TERRA_MODELS_DIR;

}  // namespace

// The extension terra._terra; the package terra (bindings/python/terra/__init__.py) re-exports it.
PYBIND11_MODULE(_terra, mod) {
  mod.doc() = "terra: how a wheel or tire behaves on sand and soft soil (Bekker-Wong-Janosi model)";
  mod.attr("__version__") = TERRA_VERSION;
  mod.attr("models_dir") = models_dir;
  mod.def(
      "_set_models_dir",
      [self = py::handle(mod)](const std::string& d) {  // borrowed: an extension module is never unloaded
        models_dir = d;
        self.attr("models_dir") = d;
      },
      py::arg("path"), "The directory of Model.default()'s model files (terra/__init__.py: the package's models/)");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const terra::error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  py::class_<PyModel>(mod, "Model", "A wheel on a soil: soil, wheel, contact rule and effects (MODEL.md §9).")
      .def(py::init(&PyModel::from_tables), py::arg("soil"), py::arg("wheel"), py::arg("tread") = py::none(),
           py::arg("contact") = py::none(), py::arg("effects") = py::none(),
           "From tables as dicts with the model file's keys, e.g. soil={'n': 1.1, 'k_c': 990, ...}")
      .def_static("from_files", &PyModel::from_files, py::arg("paths"), py::arg("set") = std::vector<std::string>{},
                  "Model files merged in order (the CLI's --model), then 'table.key=value' overrides (--set)")
      .def_static("from_toml", &PyModel::from_toml, py::arg("text"), py::arg("name") = "<text>")
      .def_static(
          "default",
          [](const std::vector<std::string>& set) {
            const std::string d = models_dir;
            return PyModel::from_files({d + "/soils/dry_sand.toml", d + "/wheels/205_55_R16_slick.toml",
                                        d + "/contact/seed_paper.toml"},
                                       set);
          },
          py::arg("set") = std::vector<std::string>{},
          "The CLI's default: dry sand (LLL), 205/55 R16 slick, the seed paper's contact rule")
      .def("solve", &PyModel::solve, py::arg("load"), py::arg("slip"), py::arg("theta1_guess") = 0.0,
           py::arg("slip_convention") = "terra",
           "One operating point: a dict keyed like the CLI's JSON (efficiency None when undefined); slip in "
           "slip_convention, 'terra' (i = 1 - v/(omega r)) or 'skid' ((omega r - v)/max(v, omega r), -1 locked)")
      .def("sweep", &PyModel::sweep, py::arg("load"), py::arg("slip"), py::arg("slip_convention") = "terra",
           "Broadcast load and slip arrays: a dict of numpy arrays with the CLI's keys, plus 'ok'. Releases the GIL.")
      .def("compare", &PyModel::compare, py::arg("dem"), py::arg("load") = 1000.0,
           "A DEM sweep CSV (terra dem sweep's sweep.csv) beside this model, as `terra compare`: {'points': [...], "
           "'failed': [...]}, the model NaN where it failed. Releases the GIL.")
      .def("derivatives", &PyModel::derivatives, py::arg("load"), py::arg("slip"), py::arg("wrt"),
           py::arg("slip_convention") = "terra",
           "Exact derivatives {output: {variable: d output / d variable}} (AutoDiff through the theta1 root)")
      .def("to_toml", &PyModel::to_toml)
      .def_property_readonly("params", &PyModel::params)
      .def("__repr__", [](const PyModel& m) { return "<terra.Model " + m.describe() + ">"; });
  mod.def("skid_from_terra", &skid_from_terra, py::arg("i"),
          "The skid-convention slip (omega r - v)/max(v, omega r) of terra's i = 1 - v/(omega r) (MODEL.md §1)");
  mod.def("terra_from_skid", &terra_from_skid, py::arg("s"),
          "terra's i = 1 - v/(omega r) of a skid-convention slip (-inf at s = -1, the locked wheel)");
  mod.def("diagnose", &run_diagnose, py::arg("model"), py::arg("data") = py::none(), py::arg("data_text") = py::none(),
          py::arg("fit") = std::vector<std::string>{}, py::arg("alpha") = 0.01, py::arg("min_gain") = 0.10,
          py::arg("max_steps") = 3, py::arg("folds") = 5, py::arg("sigma") = std::map<std::string, double>{},
          py::arg("speed") = py::none(), py::arg("slip_convention") = py::none(),
          "Where model and data disagree, the missing effect (or 'none'): the dict of `terra diagnose --json`");
  mod.def("diagnose_batch", &run_diagnose_batch, py::arg("model"), py::arg("data"), py::arg("batch"),
          py::arg("fit") = std::vector<std::string>{}, py::arg("alpha") = 0.01, py::arg("min_gain") = 0.10,
          py::arg("max_steps") = 3, py::arg("folds") = 5, py::arg("sigma") = std::map<std::string, double>{},
          py::arg("speed") = py::none(),
          "`terra diagnose --batch`: each data file diagnosed into the directory `batch` (a rerun resumes); "
          "dict of rows (summary CSV rows), results (each file's JSON path), resumed, summary (its path), columns");
  mod.def("bevameter_fit", &run_bevameter_fit, py::arg("plates") = py::none(), py::arg("shear") = py::none(),
          py::arg("plates_text") = py::none(), py::arg("shear_text") = py::none(), py::arg("out") = py::none(),
          py::arg("min_sinkage") = 0.0, py::arg("max_sinkage") = std::numeric_limits<double>::infinity(),
          py::arg("density") = 0.0, py::arg("name") = py::none(),
          "Bekker n, k_c, k_phi, Janosi K and Mohr-Coulomb c, phi from a bevameter's CSVs (paths or text); "
          "the soil file written to out: the dict of `terra bevameter fit --json`");
  mod.def("brake", &run_brake, py::arg("model"), py::arg("case") = "step", py::arg("v0") = 10.0, py::arg("mass") = 400.0,
          py::arg("inertia") = 1.5, py::arg("load") = 0.0, py::arg("brake_torque") = 3000.0, py::arg("ramp") = 1.0,
          py::arg("target_skid") = -0.15, py::arg("kp") = 20000.0, py::arg("ki") = 200000.0, py::arg("cutoff") = 2.0,
          py::arg("dt") = 1e-3, py::arg("max_time") = 60.0,
          "`terra brake`: a quarter vehicle braking from v0 (case step, ramp or abs): the summary and the samples "
          "(numpy arrays, slip in the skid convention). Releases the GIL.");
  mod.def("launch", &run_launch, py::arg("model"), py::arg("case") = "step", py::arg("mass") = 400.0, py::arg("inertia") = 1.5,
          py::arg("load") = 0.0, py::arg("torque") = 1000.0, py::arg("ramp") = 1.0, py::arg("ramp_from") = std::nullopt,
          py::arg("target_slip") = 0.3, py::arg("kp") = 2000.0, py::arg("ki") = 20000.0, py::arg("v0") = 0.1,
          py::arg("power") = 30000.0, py::arg("duration") = 4.0, py::arg("dt_out") = 1e-3, py::arg("slip_convention") = "terra",
          "`terra launch`: a quarter vehicle launching (case step, ramp or controller; ramp_from None: the creep torque): "
          "the summary and the samples (numpy arrays, slip in slip_convention). Releases the GIL.");
  mod.def("synth", &run_synth, py::arg("model"), py::arg("loads"), py::arg("slips"),
          py::arg("channels") = std::vector<std::string>{"drawbar_pull", "torque", "sinkage"}, py::arg("noise") = 0.02,
          py::arg("seed") = 1, py::arg("missing") = 0.0, py::arg("write_sigma") = true,
          py::arg("speeds") = std::vector<double>{}, py::arg("slip_convention") = "terra", py::arg("replicates") = 1,
          py::arg("load_scatter") = 0.0,
          "Measured-format CSV text (MODEL.md §8) from the model; slips in slip_convention, replicates trials per "
          "point, each trial's load scattered by load_scatter (a fraction)");
}
