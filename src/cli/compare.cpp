// terra compare: DEM soil-bin sweeps (terra dem sweep's sweep.csv) beside the analytic model on the
// same sand (a soil file, e.g. from terra dem bevameter): drawbar pull, torque and sinkage against
// slip in one table and one plot, per tire (the treaded tire through its model file's tread, the
// equivalent radius of seed Eq. 13).
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "common/json.hpp"
#include "plot.hpp"
#include "terra/core/error.hpp"
#include "terra/io/compare.hpp"

namespace terra::cli {
namespace {

struct CompareOptions {
  std::vector<std::string> dem;     // NAME=sweep.csv
  std::vector<std::string> wheels;  // NAME=wheel.toml (default models/wheels/205_55_R16_NAME.toml)
  std::string soil;
  std::string contact;
  std::vector<std::string> overrides;
  double load = 1000.0;
  std::string plot = "compare.png";
  bool no_plot = false;
  std::string csv;
  bool json = false;
  SlipConvention convention = SlipConvention::terra;  // the DEM bin's slips are driven: the same in both
};

// One DEM point of a sweep.csv (terra/io/sweep_csv.hpp).
using DemPoint = io::SweepPoint;

auto split_pair(const std::string& s, const char* option) -> std::pair<std::string, std::string> {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == s.size()) raise_field(option, s, "must be NAME=FILE");
  return {s.substr(0, eq), s.substr(eq + 1)};
}

void run_compare(const CompareOptions& o) {
  if (o.dem.empty()) raise_field("--dem", "none", "name at least one NAME=sweep.csv");
  if (o.soil.empty()) raise_field("--soil", "''", "must name a soil file (e.g. from terra dem bevameter)");
  if (!(o.load > 0.0 && std::isfinite(o.load))) raise_field("--load", fmt::format("{}", o.load), "must be > 0 (N)");
  const std::string contact = o.contact.empty() ? models_dir() + "/contact/seed_paper.toml" : o.contact;
  struct Tire {
    std::string name;
    std::vector<DemPoint> dem;
    std::vector<WheelState<double>> model;
    std::vector<std::string> failed;
    std::string description;
  };
  std::vector<Tire> tires;
  for (const std::string& d : o.dem) {
    const auto [name, file] = split_pair(d, "--dem");
    std::string wheel = models_dir() + "/wheels/205_55_R16_" + name + ".toml";
    for (const std::string& w : o.wheels) {
      const auto [wn, wf] = split_pair(w, "--wheel");
      if (wn == name) wheel = wf;
    }
    Tire t{name, io::read_sweep_csv(file), {}, {}, {}};
    const io::ModelSpec spec = io::load_model({o.soil, wheel, contact}, o.overrides);
    t.description = describe(spec);
    io::ModelAtPoints m = io::model_at_points(spec, t.dem, o.load);
    t.model = std::move(m.states);
    t.failed = std::move(m.failed);
    tires.push_back(std::move(t));
  }

  auto model_value = [](const WheelState<double>& s, int q) {
    return q == 0 ? s.drawbar_pull : q == 1 ? s.torque : s.sinkage;
  };
  if (!o.csv.empty()) {
    std::string csv = slip_convention_comment(o.convention) + "\n";
    csv += "tire,slip,dem_drawbar_pull_N,dem_drawbar_pull_N_sd,model_drawbar_pull_N,dem_torque_Nm,dem_torque_Nm_sd,"
                      "model_torque_Nm,dem_sinkage_m,dem_sinkage_m_sd,model_sinkage_m\n";
    for (const Tire& t : tires)
      for (std::size_t k = 0; k < t.dem.size(); ++k) {
        csv += fmt::format("{},{}", t.name, t.dem[k].slip);
        for (int q = 0; q < 3; ++q) csv += fmt::format(",{:.6g},{:.6g},{:.6g}", t.dem[k].v[q], t.dem[k].sd[q], model_value(t.model[k], q));
        csv += "\n";
      }
    runtime::write_durably(o.csv, csv);
  }
  if (!o.no_plot) {
    plot::Figure f;
    f.title = fmt::format("DEM (points, +- sd) and the model on the same sand (lines), W = {} N", o.load);
    f.xlabel = "slip";
    const char* labels[3] = {"drawbar pull [N]", "drive torque [N m]", "sinkage [mm]"};
    for (int q = 0; q < 3; ++q) {
      plot::Panel p{labels[q], {}};
      for (std::size_t ti = 0; ti < tires.size(); ++ti) {
        const Tire& t = tires[ti];
        const double scale = q == 2 ? 1e3 : 1.0;
        plot::Series dem{t.name + " DEM", {}, {}, true};
        plot::Series err{"", {}, {}, true};
        plot::Series model{t.name + " model", {}, {}};
        dem.colour = err.colour = model.colour = static_cast<int>(ti);
        err.marker_scale = 0.5;
        for (std::size_t k = 0; k < t.dem.size(); ++k) {
          dem.x.push_back(t.dem[k].slip);
          dem.y.push_back(scale * t.dem[k].v[q]);
          for (double s : {-1.0, 1.0}) {
            err.x.push_back(t.dem[k].slip);
            err.y.push_back(scale * (t.dem[k].v[q] + s * t.dem[k].sd[q]));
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
    plot::write_png(f, o.plot);
  }
  if (o.json) {
    json::Value list = json::Value::array();
    for (const Tire& t : tires) {
      json::Value pts = json::Value::array();
      for (std::size_t k = 0; k < t.dem.size(); ++k) {
        json::Value p;
        p["slip"] = t.dem[k].slip;
        p["dem_drawbar_pull_N"] = t.dem[k].v[0];
        p["dem_drawbar_pull_N_sd"] = t.dem[k].sd[0];
        p["model_drawbar_pull_N"] = model_value(t.model[k], 0);
        p["dem_torque_Nm"] = t.dem[k].v[1];
        p["dem_torque_Nm_sd"] = t.dem[k].sd[1];
        p["model_torque_Nm"] = model_value(t.model[k], 1);
        p["dem_sinkage_m"] = t.dem[k].v[2];
        p["dem_sinkage_m_sd"] = t.dem[k].sd[2];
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
    j["load_N"] = json::number(o.load, json::Digits::shortest);  // as given (the points: 8 digits)
    j["soil"] = o.soil;
    j["tires"] = std::move(list);
    j["slip_convention"] = to_string(o.convention);
    fmt::print("{}\n", json::dump(j, json::Digits::g8));
  } else {
    for (const Tire& t : tires) {
      fmt::print("# {}: DEM sweep vs {}\n", t.name, t.description);
      fmt::print("{:>6} {:>22} {:>10} {:>20} {:>10} {:>18} {:>10}\n", "slip", "DEM DP [N]", "model", "DEM T [N m]", "model",
                 "DEM z [mm]", "model");
      for (std::size_t k = 0; k < t.dem.size(); ++k) {
        const DemPoint& p = t.dem[k];
        fmt::print("{:>6.3f} {:>12.1f} +- {:<6.1f} {:>10.1f} {:>10.1f} +- {:<6.1f} {:>10.1f} {:>8.1f} +- {:<6.1f} {:>10.1f}\n", p.slip,
                   p.v[0], p.sd[0], t.model[k].drawbar_pull, p.v[1], p.sd[1], t.model[k].torque, 1e3 * p.v[2], 1e3 * p.sd[2],
                   1e3 * t.model[k].sinkage);
      }
      for (const std::string& s : t.failed) fmt::print("model: {}\n", s);
    }
    if (!o.no_plot) fmt::print("wrote {}\n", o.plot);
    if (!o.csv.empty()) fmt::print("wrote {}\n", o.csv);
  }
}

}  // namespace

void setup_compare(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* c = app.add_subcommand(
      "compare", "DEM soil-bin sweeps beside the analytic model on the same sand: drawbar pull, torque, sinkage");
  c->add_option("--dem", o->dem, "NAME=sweep.csv (terra dem sweep's); NAME picks models/wheels/205_55_R16_NAME.toml")
      ->required();
  c->add_option("--wheel", o->wheels, "NAME=wheel.toml: another wheel model for a DEM sweep");
  c->add_option("--soil", o->soil, "The sand's soil file (e.g. from terra dem bevameter)")->required();
  c->add_option("--contact", o->contact, "Contact rule file (default models/contact/seed_paper.toml)");
  c->add_option("--set", o->overrides, "KEY=VALUE overrides of the model, as for solve");
  c->add_option("--load", o->load, "Vertical load W, N (the DEM sweeps' load)")->capture_default_str();
  c->add_option("--plot", o->plot, "PNG: three panels against slip")->capture_default_str();
  c->add_flag("--no-plot", o->no_plot, "Do not write the PNG");
  c->add_option("--csv", o->csv, "CSV of the table");
  c->add_flag("--json", o->json, "Print one JSON object");
  add_slip_convention(*c, o->convention);
  c->callback([o] { run_compare(*o); });
}

}  // namespace terra::cli
