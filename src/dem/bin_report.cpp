// The soil-bin test as asked for and as reported (terra/dem/bin_report.hpp).
#include "terra/dem/bin_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <utility>

#include "common/json.hpp"
#include "contact_json.hpp"
#include "terra/core/error.hpp"
#include "terra/dem/fields.hpp"
#include "terra/dem/tire.hpp"

namespace terra::dem {
namespace {

namespace fs = std::filesystem;

auto num(double v) -> std::string { return fmt::format("{}", v); }
auto given(double v) -> bool { return !std::isnan(v); }
// A choice's number in terra.meta: all its digits, or "none" for the scale's.
auto meta_value(double v) -> std::string { return given(v) ? fmt::format("{:.17g}", v) : "none"; }

}  // namespace

auto bin_settings(const BinChoice& c) -> BinSettings {
  BinSettings s;
  if (c.scale == "smoke") s = BinSettings::smoke();
  else if (c.scale == "default") s = BinSettings::default_scale();
  else if (c.scale == "paper" || c.scale == "seed") s = BinSettings::paper_scale();
  else raise_field("scale", c.scale, "must be smoke, default or paper");
  if (given(c.speed)) s.speed = c.speed;
  if (given(c.rubber_restitution)) s.sand.rubber_restitution = c.rubber_restitution;
  if (given(c.rubber_static_friction)) s.sand.rubber_static_friction = c.rubber_static_friction;
  if (given(c.rubber_rolling_friction)) s.sand.rubber_rolling_friction = c.rubber_rolling_friction;
  if (given(c.drive_ramp_time)) s.drive_ramp_time = c.drive_ramp_time;
  if (given(c.sand_rolling_friction)) s.sand.rolling_friction = c.sand_rolling_friction;
  if (given(c.bin_length)) {
    // the drive ends as far from the far wall as the scale's does
    if (!(c.bin_length > 0.0 && std::isfinite(c.bin_length))) raise_field("bin_length", num(c.bin_length), "must be > 0 (m)");
    s.end_x += c.bin_length - s.sand.length;
    s.sand.length = c.bin_length;
  }
  if (given(c.grain_radius)) {
    if (!(c.grain_radius > 0.0 && c.grain_radius <= 0.05)) raise_field("grain_radius", num(c.grain_radius), "must satisfy 0 < R <= 0.05 (m)");
    s.sand.radius = c.grain_radius;
  }
  s.sand.contact = c.contact;
  s.load = c.load;
  s.tire_mass = c.tire_mass;
  check_rows(s.sand);  // the rows' own rules, named by the settings (validate adds the rest)
  check_rows(s);
  return s;
}

auto bed_label(const BinChoice& c) -> std::string {
  // Eq. 26's beds keep the names they had before the law could be chosen
  std::string label = given(c.grain_radius) ? fmt::format("{}_R{:.4g}mm", c.scale, 1e3 * c.grain_radius) : c.scale;
  if (c.contact.rolling != RollingLaw::eq26) label += std::string("_") + rolling_law_name(c.contact.rolling);
  if (c.contact.torsion) label += "_torsion";
  if (c.contact.tangential != TangentialCap::total) label += std::string("_") + tangential_cap_name(c.contact.tangential);
  return label;
}

auto bed_file(const std::string& work, const std::string& label, std::uint64_t seed) -> std::string {
  return (fs::path(work) / fmt::format("bed_{}_seed{}.ckpt", label, seed)).string();
}

auto tire_mesh(const BinChoice& c) -> TriangleMesh {
  if (c.tire == "slick") return make_tire(TireGeometry::slick());
  if (c.tire == "treaded") return make_tire(TireGeometry::treaded());
  if (c.tire.size() > 4 && c.tire.substr(c.tire.size() - 4) == ".stl") {
    if (!(c.stl_scale > 0.0 && std::isfinite(c.stl_scale))) raise_field("stl_scale", num(c.stl_scale), "must be > 0");
    return read_stl(c.tire, c.stl_scale);
  }
  raise_field("tire", c.tire, "must be slick, treaded or an .stl file (axle along y through the origin, metres)");
}

auto bin_meta(const BinChoice& c, double slip, std::uint64_t seed) -> std::map<std::string, std::string> {
  std::map<std::string, std::string> m{{"tire", c.tire},
          {"stl_scale", fmt::format("{:.17g}", c.stl_scale)},
          {"scale", c.scale},
          {"slip", fmt::format("{:.17g}", slip)},
          {"seed", fmt::format("{}", seed)},
          {"speed", meta_value(c.speed)},
          {"load", fmt::format("{:.17g}", c.load)},
          {"tire_mass", fmt::format("{:.17g}", c.tire_mass)},
          {"rubber_restitution", meta_value(c.rubber_restitution)},
          {"rubber_friction", meta_value(c.rubber_static_friction)},
          {"rubber_rolling_friction", meta_value(c.rubber_rolling_friction)},
          {"ramp_time", meta_value(c.drive_ramp_time)},
          {"sand_rolling_friction", meta_value(c.sand_rolling_friction)},
          {"bin_length", meta_value(c.bin_length)}};
  m.merge(contact_meta(c.contact));
  return m;
}

auto read_bin_choice(const std::map<std::string, std::string>& m, const std::string& file) -> BinChoice {
  BinChoice c;
  c.tire = meta_text(m, "tire", file);
  c.scale = meta_text(m, "scale", file);
  c.speed = meta_number(m, "speed", file);
  c.load = meta_number(m, "load", file);
  c.tire_mass = meta_number(m, "tire_mass", file);
  c.rubber_restitution = meta_number(m, "rubber_restitution", file);
  c.rubber_static_friction = meta_number(m, "rubber_friction", file);
  c.rubber_rolling_friction = meta_number(m, "rubber_rolling_friction", file);
  c.drive_ramp_time = meta_number(m, "ramp_time", file);
  c.sand_rolling_friction = meta_number(m, "sand_rolling_friction", file);
  c.bin_length = meta_number(m, "bin_length", file);
  // decks exported before the law could be chosen ran cdt with torsion (torsionTorque on)
  c.contact = read_contact_meta(m, file);
  return c;
}

auto bin_run_meta(const std::map<std::string, std::string>& meta, const std::string& file) -> LiggghtsRunMeta {
  const BinChoice c = read_bin_choice(meta, file);
  return LiggghtsRunMeta{bin_settings(c), c.tire, c.scale};
}

// --- figures ----------------------------------------------------------------------------------------

namespace {

auto marker(const std::string& label, double t, double lo, double hi) -> plot::Series {
  plot::Series m{label, {t, t}, {lo, hi}};
  m.colour = 7;
  m.line_style = 2;
  return m;
}

auto time_figures(const std::string& title, const BinResult& r, const BinSettings& s) -> std::vector<NamedFigure> {
  plot::Series dp{"sand on tire, x", {}, {}};
  plot::Series fz{"sand on tire, z", {}, {}};
  plot::Series tq{"drive torque", {}, {}};
  plot::Series sk{"sinkage", {}, {}};
  for (const BinSample& b : r.series) {
    dp.x.push_back(b.t);
    dp.y.push_back(b.force_x);
    fz.x.push_back(b.t);
    fz.y.push_back(b.force_z);
    tq.x.push_back(b.t);
    tq.y.push_back(b.torque);
    sk.x.push_back(b.t);
    sk.y.push_back(1e3 * b.sinkage);
  }
  plot::Series load{fmt::format("load {} N", s.load), {r.series.front().t, r.series.back().t}, {s.load, s.load}};
  load.colour = 7;
  load.line_style = 3;
  plot::Figure f;
  f.title = title + fmt::format(": steady from t = {:.3f} s (dashed); pull drift {:+.0f} +- {:.0f} N: {}", r.t_steady_s,
                                r.pull_drift.drift, r.pull_drift.drift_ci, r.steady ? "steady" : "NOT STEADY");
  f.xlabel = "t [s] (from the start of the lowering)";
  double lo = 0.0, hi = 0.0;
  for (double v : dp.y) lo = std::min(lo, v), hi = std::max(hi, v);
  f.panels.push_back({"drawbar pull [N]", {dp, marker("steady phase", r.t_steady_s, lo, hi)}});
  f.panels.push_back({"vertical force [N]", {fz, load}});
  f.panels.push_back({"drive torque [N m]", {tq}});
  f.height_px_per_panel = 260;
  f.legend_width = 0.3;
  plot::Figure g;
  g.title = title + fmt::format(": sinkage {:.1f} (touch {:.1f}) +- {:.1f} mm, drift {:+.1f} +- {:.1f} mm: {}", 1e3 * r.sinkage_m,
                                1e3 * r.sinkage_touch_m, 1e3 * r.sinkage_sd_m, 1e3 * r.sinkage_drift.drift,
                                1e3 * r.sinkage_drift.drift_ci, r.steady ? "steady" : "NOT STEADY");
  g.xlabel = f.xlabel;
  double smax = 0.0;
  for (double v : sk.y) smax = std::max(smax, v);
  plot::Series skt{"from the touch height", {}, {}};
  skt.colour = 3;
  for (const BinSample& b : r.series) skt.x.push_back(b.t), skt.y.push_back(1e3 * (b.sinkage - (r.reference_z_m - r.touch_z_m)));
  for (double v : skt.y) smax = std::max(smax, v);
  g.panels.push_back({"sinkage [mm]", {sk, skt, marker("steady phase", r.t_steady_s, 0.0, smax)}});
  return {{"force.png", std::move(f)}, {"sinkage.png", std::move(g)}};
}

// The flow field: arrows along the mean velocity, 1.5 cells long for the fastest cell and
// √(|v| / v_max) of that for the others (so that the slow zones show their direction).
auto flow_figure(const std::string& title, const BinResult& r) -> plot::Figure {
  const FlowField& fl = r.flow;
  double vmax = 0.0;
  for (std::size_t c = 0; c < fl.vx.size(); ++c)
    if (fl.hits[c] >= 3) vmax = std::max(vmax, std::hypot(fl.vx[c], fl.vz[c]));
  plot::Series arrows{fmt::format("velocity (max {:.2f} m/s)", vmax), {}, {}};
  arrows.colour = 0;
  for (int k = 0; k < fl.nz; ++k)
    for (int i = 0; i < fl.nx; ++i) {
      const auto c = static_cast<std::size_t>(k * fl.nx + i);
      if (fl.hits[c] < 3 || vmax <= 0.0) continue;
      arrows.x.push_back(1e3 * (fl.x0 + (i + 0.5) * fl.cell));
      arrows.y.push_back(1e3 * (k + 0.5) * fl.cell);
      const double speed = std::hypot(fl.vx[c], fl.vz[c]);
      const double len = speed > 0.0 ? 1e3 * 1.5 * fl.cell * std::sqrt(speed / vmax) / speed : 0.0;
      arrows.u.push_back(len * fl.vx[c]);
      arrows.v.push_back(len * fl.vz[c]);
    }
  plot::Series rim{"tire (steady mean)", {}, {}};
  rim.colour = 1;
  const double zc = r.reference_z_m - r.sinkage_m;
  const double rr = r.reference_z_m - r.surface_z_m;
  const double ztop = fl.nz * fl.cell;  // the field's top (a quarter radius above the surface)
  for (int k = 0; k <= 180; ++k) {
    const double a = std::numbers::pi * (1.0 + k / 180.0);
    if (zc + rr * std::sin(a) > ztop) continue;  // the part of the rim in the field's window
    rim.x.push_back(1e3 * rr * std::cos(a));
    rim.y.push_back(1e3 * (zc + rr * std::sin(a)));
  }
  plot::Series surface{"original surface", {1e3 * fl.x0, 1e3 * -fl.x0}, {1e3 * r.surface_z_m, 1e3 * r.surface_z_m}};
  surface.colour = 7;
  surface.line_style = 2;
  plot::Figure q;
  q.title = title + ": mid-plane sand flow (ground frame), steady phase";
  q.xlabel = "x - x_tire [mm] (travel to the right)";
  q.panels.push_back({"z [mm]", {arrows, rim, surface}});
  q.equal_aspect = true;
  q.width_px = 1400;
  q.height_px_per_panel = 480;
  q.legend_width = 0.27;
  return q;
}

// The side view coloured as the paper's Figs. 13 and 17.
auto side_figure(const std::string& title, const BinResult& r) -> plot::Figure {
  plot::Series above{"above the surface", {}, {}, true};
  plot::Series on{"on it", {}, {}, true};
  plot::Series below{"below it", {}, {}, true};
  above.colour = 1;
  on.colour = 0;
  below.colour = 2;
  for (plot::Series* p : {&above, &on, &below}) p->marker_scale = 0.4;
  // around the tire at the end of the run: from 3 radii behind it to 1 ahead, the top 4 radii of sand
  const double rr = r.reference_z_m - r.surface_z_m;
  const double xe = r.series.back().x, ze = r.series.back().z;
  for (const SidePoint& p : r.side) {
    if (p.x < xe - 3.0 * rr || p.x > xe + rr || p.z < r.surface_z_m - 0.5 * rr) continue;
    plot::Series& t = p.level > 0 ? above : p.level == 0 ? on : below;
    t.x.push_back(1e3 * p.x);
    t.y.push_back(1e3 * p.z);
  }
  plot::Series wheel{"tire", {}, {}};
  wheel.colour = 7;
  for (int k = 0; k <= 360; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 360.0;
    if (ze + rr * std::sin(a) > r.surface_z_m + 0.3 * rr) continue;
    wheel.x.push_back(1e3 * (xe + rr * std::cos(a)));
    wheel.y.push_back(1e3 * (ze + rr * std::sin(a)));
  }
  plot::Figure sv;
  sv.title = title + ": the rut, mid-plane slab at the end";
  sv.xlabel = "x [mm]";
  sv.panels.push_back({"z [mm]", {above, on, below, wheel}});
  sv.equal_aspect = true;
  sv.width_px = 1400;
  sv.height_px_per_panel = 520;
  sv.legend_width = 0.26;
  return sv;
}

// The grains' paths as the tire passes (the paper's Figs. 13 and 17), coloured by where they end.
auto trajectory_figure(const std::string& title, const BinResult& r) -> plot::Figure {
  plot::Series up{"ends above the surface", {}, {}}, level{"ends on it", {}, {}}, down{"ends below it", {}, {}};
  up.colour = 1;
  level.colour = 0;
  down.colour = 2;
  plot::Series start{"start", {}, {}, true};
  start.colour = 7;
  start.marker_scale = 0.35;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo;
  for (const Trajectory& p : r.trajectories) {
    plot::Series& t = p.level > 0 ? up : p.level == 0 ? level : down;
    for (std::size_t k = 0; k < p.x.size(); ++k) {
      t.x.push_back(1e3 * p.x[k]);
      t.y.push_back(1e3 * p.z[k]);
      xlo = std::min(xlo, p.x[k]);
      xhi = std::max(xhi, p.x[k]);
    }
    t.x.push_back(nan);  // a break between paths
    t.y.push_back(nan);
    start.x.push_back(1e3 * p.x.front());
    start.y.push_back(1e3 * p.z.front());
  }
  plot::Series orig{"original surface", {1e3 * xlo, 1e3 * xhi}, {1e3 * r.surface_z_m, 1e3 * r.surface_z_m}};
  orig.colour = 7;
  orig.line_style = 2;
  plot::Figure tf;
  tf.title = title + fmt::format(": paths of {} grains near the surface as the tire passes", r.trajectories.size());
  tf.xlabel = "x [mm] (ground frame; travel to the right)";
  tf.panels.push_back({"z [mm]", {up, level, down, start, orig}});
  tf.equal_aspect = true;
  tf.width_px = 1400;
  tf.height_px_per_panel = 520;
  tf.legend_width = 0.28;
  return tf;
}

}  // namespace

auto run_figures(const std::string& title, const BinResult& r, const BinSettings& s) -> std::vector<NamedFigure> {
  std::vector<NamedFigure> out = time_figures(title, r, s);
  out.push_back({"flow.png", flow_figure(title, r)});
  out.push_back({"side.png", side_figure(title, r)});
  if (!r.trajectories.empty()) out.push_back({"trajectories.png", trajectory_figure(title, r)});
  return out;
}

auto sweep_figure(const std::vector<SweepPoint>& points, const std::string& title, int seeds) -> plot::Figure {
  plot::Series dp{"drawbar pull", {}, {}}, t{"drive torque", {}, {}}, z{"sinkage", {}, {}};
  plot::Series dpe{"+- sd", {}, {}, true}, te{"+- sd", {}, {}, true}, ze{"+- sd", {}, {}, true};
  for (const SweepPoint& p : points) {
    dp.x.push_back(p.slip), dp.y.push_back(p.drawbar_pull_N);
    t.x.push_back(p.slip), t.y.push_back(p.torque_Nm);
    z.x.push_back(p.slip), z.y.push_back(1e3 * p.sinkage_m);
    for (double s : {-1.0, 1.0}) {
      dpe.x.push_back(p.slip), dpe.y.push_back(p.drawbar_pull_N + s * p.drawbar_pull_sd_N);
      te.x.push_back(p.slip), te.y.push_back(p.torque_Nm + s * p.torque_sd_Nm);
      ze.x.push_back(p.slip), ze.y.push_back(1e3 * (p.sinkage_m + s * p.sinkage_sd_m));
    }
  }
  for (plot::Series* e : {&dpe, &te, &ze}) e->colour = 0, e->marker_scale = 0.6;
  plot::Series dpn{"not steady", {}, {}, true}, tn{"not steady", {}, {}, true}, zn{"not steady", {}, {}, true};
  for (const SweepPoint& p : points)
    if (!p.steady) {
      dpn.x.push_back(p.slip), dpn.y.push_back(p.drawbar_pull_N);
      tn.x.push_back(p.slip), tn.y.push_back(p.torque_Nm);
      zn.x.push_back(p.slip), zn.y.push_back(1e3 * p.sinkage_m);
    }
  for (plot::Series* e : {&dpn, &tn, &zn}) e->colour = 1, e->marker_scale = 1.4;
  plot::Series zt{"sinkage from the touch height", {}, {}};
  zt.colour = 3;
  for (const SweepPoint& p : points) zt.x.push_back(p.slip), zt.y.push_back(1e3 * p.sinkage_touch_m);
  plot::Figure f;
  f.title = title + fmt::format(" ({} seed{})", seeds, seeds > 1 ? "s" : "");
  f.xlabel = "slip";
  auto with = [](std::vector<plot::Series> v, const plot::Series& n) {
    if (!n.x.empty()) v.push_back(n);
    return v;
  };
  f.panels.push_back({"drawbar pull [N]", with({dp, dpe}, dpn)});
  f.panels.push_back({"drive torque [N m]", with({t, te}, tn)});
  f.panels.push_back({"sinkage [mm]", with({z, ze, zt}, zn)});
  return f;
}

// --- JSON and text ----------------------------------------------------------------------------------

namespace {

// The point's keys, added to j (a point of a sweep's list, or the one point's keys beside the run's).
void add_point(json::Value& j, const SweepPoint& p) {
  j["slip"] = p.slip;
  j["seeds"] = p.seeds;
  j["drawbar_pull_N"] = p.drawbar_pull_N;
  j["drawbar_pull_N_sd"] = p.drawbar_pull_sd_N;
  j["vertical_force_N"] = p.vertical_force_N;
  j["vertical_force_N_sd"] = p.vertical_force_sd_N;
  j["torque_Nm"] = p.torque_Nm;
  j["torque_Nm_sd"] = p.torque_sd_Nm;
  j["sinkage_m"] = p.sinkage_m;
  j["sinkage_m_sd"] = p.sinkage_sd_m;
  j["sinkage_touch_m"] = p.sinkage_touch_m;
  j["sinkage_touch_m_sd"] = p.sinkage_touch_sd_m;
  j["steady"] = p.steady;
}

auto run_json(const BinRunView& v) -> json::Value {
  const BinResult& r = *v.result;
  json::Value j;
  j["slip"] = v.job.slip;
  j["seed"] = v.job.seed;
  j["drawbar_pull_N"] = r.drawbar_pull_N;
  j["vertical_force_N"] = r.vertical_force_N;
  j["torque_Nm"] = r.torque_Nm;
  j["sinkage_m"] = r.sinkage_m;
  j["sinkage_touch_m"] = r.sinkage_touch_m;
  j["steady"] = r.steady;
  j["drawbar_pull_drift_N"] = r.pull_drift.drift;
  j["drawbar_pull_drift_ci_N"] = r.pull_drift.drift_ci;
  j["sinkage_drift_m"] = r.sinkage_drift.drift;
  j["sinkage_drift_ci_m"] = r.sinkage_drift.drift_ci;
  j["steady_samples"] = r.steady_samples;
  j["lowered_sinkage_m"] = r.lowered_sinkage_m;
  j["lowered_sinkage_touch_m"] = r.lowered_sinkage_touch_m;
  j["surface_z_m"] = r.surface_z_m;
  j["touch_z_m"] = r.touch_z_m;
  j["omega_rad_s"] = r.omega_rad_s;
  j["time_step_s"] = r.time_step_s;
  j["particles"] = r.particles;
  j["steps"] = r.steps;
  j["wall_seconds"] = r.wall_seconds;
  return j;
}

}  // namespace

auto bin_json(const BinReportHead& h, const std::vector<BinRunView>& runs, const std::vector<SweepPoint>& points, bool as_sweep,
              std::size_t resumed) -> std::string {
  const BinSettings& base = h.base;
  json::Value j;
  j["tire"] = h.tire;
  j["scale"] = h.scale;
  j["load_N"] = base.load;
  j["speed_m_s"] = base.speed;
  j["tire_mass_kg"] = base.tire_mass;
  j["particles"] = h.particles;
  j["grain_radius_m"] = base.sand.radius;
  j["bin_m"] = {base.sand.length, base.sand.width, base.sand.depth};
  j["steady_from"] = base.steady_from;
  j["drive_ramp_time_s"] = base.drive_ramp_time;
  json::Value rubber;
  rubber["restitution"] = base.sand.rubber_restitution;
  rubber["static_friction"] = base.sand.rubber_static_friction;
  rubber["rolling_friction"] = base.sand.rubber_rolling_friction;
  j["rubber"] = std::move(rubber);
  add_contact_json(j, base.sand.contact);
  j["seconds"] = h.seconds;
  json::Value list = json::Value::array();
  for (const BinRunView& r : runs) list.push_back(run_json(r));
  j["runs"] = std::move(list);
  if (as_sweep) {
    j["resumed_points"] = resumed;
    json::Value ps = json::Value::array();
    for (const SweepPoint& p : points) {
      json::Value q;
      add_point(q, p);
      ps.push_back(std::move(q));
    }
    j["points"] = std::move(ps);
  } else if (!points.empty()) {
    add_point(j, points[0]);
  }
  return json::dump(j, json::Digits::g10);
}

auto points_table(const std::vector<SweepPoint>& points) -> std::string {
  std::string out = fmt::format("{:>6} {:>18} {:>18} {:>16} {:>14} {:>13} {}\n", "slip", "drawbar pull [N]", "vertical [N]",
                                "torque [N m]", "sinkage [mm]", "touch [mm]", "steady");
  for (const SweepPoint& p : points)
    out += fmt::format("{:>6.3f} {:>10.1f} +- {:<5.1f} {:>10.1f} +- {:<5.1f} {:>8.1f} +- {:<5.1f} {:>6.1f} +- {:<5.1f} {:>13.1f} {}\n",
                       p.slip, p.drawbar_pull_N, p.drawbar_pull_sd_N, p.vertical_force_N, p.vertical_force_sd_N, p.torque_Nm,
                       p.torque_sd_Nm, 1e3 * p.sinkage_m, 1e3 * p.sinkage_sd_m, 1e3 * p.sinkage_touch_m,
                       p.steady ? "yes" : "NOT STEADY");
  return out;
}

auto drift_line(const BinRunView& run) -> std::string {
  const BinResult& r = *run.result;
  return fmt::format("# slip {} seed {}: drift over the steady window: pull {:+.1f} N (95 % +- {:.1f}), sinkage {:+.2f} mm "
                     "(95 % +- {:.2f}): {}\n",
                     run.job.slip, run.job.seed, r.pull_drift.drift, r.pull_drift.drift_ci, 1e3 * r.sinkage_drift.drift,
                     1e3 * r.sinkage_drift.drift_ci, r.steady ? "steady" : "NOT STEADY");
}

}  // namespace terra::dem
