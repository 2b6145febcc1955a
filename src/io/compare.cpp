// The model beside a DEM sweep (terra/io/compare.hpp).
#include "terra/io/compare.hpp"

#include <fmt/format.h>

#include <cmath>

#include "common/json.hpp"
#include "terra/bekker/sweep.hpp"
#include "terra/core/error.hpp"

namespace terra::io {

auto model_at_points(const ModelSpec& spec, const std::vector<SweepPoint>& dem, double load) -> ModelAtPoints {
  for (const SweepPoint& p : dem) spec.check_operating_point(load, p.slip);
  ModelAtPoints out;
  out.states.reserve(dem.size());
  bekker::sweep(
      spec.model, dem.size(), [&](std::size_t) { return load; }, [&](std::size_t k) { return dem[k].slip; },
      [&](std::size_t k, const bekker::Solution<double>& sol) {
        if (sol.status == bekker::SolveStatus::ok) {
          out.states.push_back(sol.state);
          return;
        }
        WheelState<double> nan{};
        nan.slip = dem[k].slip;
        nan.drawbar_pull = nan.torque = nan.sinkage = std::nan("");
        out.states.push_back(nan);
        out.failed.push_back(fmt::format("slip {}: {}", dem[k].slip, bekker::failure_reason(sol)));
      },
      {.solve = {}, .warm = false});
  return out;
}

namespace {
auto model_value(const WheelState<double>& s, int q) -> double { return q == 0 ? s.drawbar_pull : q == 1 ? s.torque : s.sinkage; }
}  // namespace

auto compare_tires(const CompareRequest& r) -> std::vector<CompareTire> {
  if (r.dem.empty()) raise_field("dem", "none", "name at least one NAME=sweep.csv");
  if (r.soil.empty()) raise_field("soil", "''", "must name a soil file (e.g. from terra dem bevameter)");
  if (!(r.load > 0.0 && std::isfinite(r.load))) raise_field("load", fmt::format("{}", r.load), "must be > 0 (N)");
  const std::string contact = r.contact.empty() ? r.models_dir + "/contact/seed_paper.toml" : r.contact;
  std::vector<CompareTire> tires;
  for (const auto& [name, file] : r.dem) {
    std::string wheel = r.models_dir + "/wheels/205_55_R16_" + name + ".toml";
    for (const auto& [wn, wf] : r.wheels)
      if (wn == name) wheel = wf;
    CompareTire t{name, read_sweep_csv(file), {}, {}, {}};
    const ModelSpec spec = load_model({r.soil, wheel, contact}, r.overrides);
    t.description = spec.description();
    ModelAtPoints m = model_at_points(spec, t.dem, r.load);
    t.model = std::move(m.states);
    t.failed = std::move(m.failed);
    tires.push_back(std::move(t));
  }
  return tires;
}

auto compare_csv(const std::vector<CompareTire>& tires, SlipConvention c) -> std::string {
  std::string csv = std::string(slip_convention_line(c)) + "\n";
  csv +=
      "tire,slip,dem_drawbar_pull_N,dem_drawbar_pull_N_sd,model_drawbar_pull_N,dem_torque_Nm,dem_torque_Nm_sd,"
      "model_torque_Nm,dem_sinkage_m,dem_sinkage_m_sd,model_sinkage_m\n";
  for (const CompareTire& t : tires)
    for (std::size_t k = 0; k < t.dem.size(); ++k) {
      csv += fmt::format("{},{}", t.name, t.dem[k].slip);
      for (int q = 0; q < 3; ++q)
        csv += fmt::format(",{:.6g},{:.6g},{:.6g}", t.dem[k].channel(q), t.dem[k].channel_sd(q), model_value(t.model[k], q));
      csv += "\n";
    }
  return csv;
}

auto compare_figure(const std::vector<CompareTire>& tires, double load) -> plot::Figure {
  plot::Figure f;
  f.title = fmt::format("DEM (points, +- sd) and the model on the same sand (lines), W = {} N", load);
  f.xlabel = "slip";
  const char* labels[3] = {"drawbar pull [N]", "drive torque [N m]", "sinkage [mm]"};
  for (int q = 0; q < 3; ++q) {
    plot::Panel p{labels[q], {}};
    for (std::size_t ti = 0; ti < tires.size(); ++ti) {
      const CompareTire& t = tires[ti];
      const double scale = q == 2 ? 1e3 : 1.0;
      plot::Series dem{t.name + " DEM", {}, {}, true};
      plot::Series err{"", {}, {}, true};
      plot::Series model{t.name + " model", {}, {}};
      dem.colour = err.colour = model.colour = static_cast<int>(ti);
      err.marker_scale = 0.5;
      for (std::size_t k = 0; k < t.dem.size(); ++k) {
        dem.x.push_back(t.dem[k].slip);
        dem.y.push_back(scale * t.dem[k].channel(q));
        for (double s : {-1.0, 1.0}) {
          err.x.push_back(t.dem[k].slip);
          err.y.push_back(scale * (t.dem[k].channel(q) + s * t.dem[k].channel_sd(q)));
        }
        model.x.push_back(t.dem[k].slip);
        model.y.push_back(scale * model_value(t.model[k], q));
      }
      if (model.x.size() == 1) {  // one slip: the model's value as a short level mark (a line needs two points)
        model.x = {model.x[0] - 0.02, model.x[0] + 0.02};
        model.y = {model.y[0], model.y[0]};
      }
      err.label = t.name + " DEM +- sd";
      p.series.push_back(dem);
      p.series.push_back(err);
      p.series.push_back(model);
    }
    f.panels.push_back(p);
  }
  f.width_px = 1100;
  f.legend_width = 0.26;
  return f;
}

auto compare_json(const std::vector<CompareTire>& tires, const CompareRequest& r, SlipConvention c) -> std::string {
  json::Value list = json::Value::array();
  for (const CompareTire& t : tires) {
    json::Value pts = json::Value::array();
    for (std::size_t k = 0; k < t.dem.size(); ++k) {
      json::Value p;
      p["slip"] = t.dem[k].slip;
      p["dem_drawbar_pull_N"] = t.dem[k].drawbar_pull_N;
      p["dem_drawbar_pull_N_sd"] = t.dem[k].drawbar_pull_sd_N;
      p["model_drawbar_pull_N"] = model_value(t.model[k], 0);
      p["dem_torque_Nm"] = t.dem[k].torque_Nm;
      p["dem_torque_Nm_sd"] = t.dem[k].torque_sd_Nm;
      p["model_torque_Nm"] = model_value(t.model[k], 1);
      p["dem_sinkage_m"] = t.dem[k].sinkage_m;
      p["dem_sinkage_m_sd"] = t.dem[k].sinkage_sd_m;
      p["model_sinkage_m"] = model_value(t.model[k], 2);
      pts.push_back(std::move(p));
    }
    json::Value tj;
    tj["tire"] = t.name;
    tj["model"] = t.description;
    tj["points"] = std::move(pts);
    list.push_back(std::move(tj));
  }
  json::Value j;
  j["load_N"] = json::number(r.load, json::Digits::shortest);  // as given (the points: 8 digits)
  j["soil"] = r.soil;
  j["tires"] = std::move(list);
  j["slip_convention"] = to_string(c);
  return json::dump(j, json::Digits::g8);
}

auto compare_text(const std::vector<CompareTire>& tires) -> std::string {
  std::string out;
  for (const CompareTire& t : tires) {
    out += fmt::format("# {}: DEM sweep vs {}\n", t.name, t.description);
    out += fmt::format("{:>6} {:>22} {:>10} {:>20} {:>10} {:>18} {:>10}\n", "slip", "DEM DP [N]", "model", "DEM T [N m]", "model",
                       "DEM z [mm]", "model");
    for (std::size_t k = 0; k < t.dem.size(); ++k) {
      const SweepPoint& p = t.dem[k];
      out +=
          fmt::format("{:>6.3f} {:>12.1f} +- {:<6.1f} {:>10.1f} {:>10.1f} +- {:<6.1f} {:>10.1f} {:>8.1f} +- {:<6.1f} {:>10.1f}\n",
                      p.slip, p.drawbar_pull_N, p.drawbar_pull_sd_N, t.model[k].drawbar_pull, p.torque_Nm, p.torque_sd_Nm,
                      t.model[k].torque, 1e3 * p.sinkage_m, 1e3 * p.sinkage_sd_m, 1e3 * t.model[k].sinkage);
    }
    for (const std::string& s : t.failed) out += fmt::format("model: {}\n", s);
  }
  return out;
}

}  // namespace terra::io
