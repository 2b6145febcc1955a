// terra dem tire: the 205/55 R16 tire meshes as STL.
// terra dem bin: the seed's soil-bin test at one slip (summary, CSV time series, PNGs, flow field).
// terra dem sweep: the same over slips, resumable (a point store: no finished point is lost).
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <string>
#include <cstdlib>
#include <map>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "common/json.hpp"
#include "terra/dem/bed_io.hpp"
#include "terra/dem/bin.hpp"
#include "terra/dem/liggghts.hpp"
#include "terra/dem/repose.hpp"
#include "terra/dem/sweep.hpp"
#include "terra/dem/tire.hpp"
#include "plot.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"
#include "terra/runtime/jobs.hpp"

namespace terra::cli {
namespace {

namespace fs = std::filesystem;

// --- tire ----------------------------------------------------------------------------------------

// The tread's fields as given: unset (NaN, -1) keeps the tread's own value (slick() or treaded()).
struct TreadOptions {
  int grooves = -1;
  double groove_depth = std::numeric_limits<double>::quiet_NaN();
  double groove_width = std::numeric_limits<double>::quiet_NaN();
  double draft_deg = std::numeric_limits<double>::quiet_NaN();
  int circ_grooves = -1;
  double circ_groove_width = std::numeric_limits<double>::quiet_NaN();
  double circ_groove_depth = std::numeric_limits<double>::quiet_NaN();
};

struct TireOptions {
  std::string tread = "slick";
  dem::TireGeometry g = dem::TireGeometry::slick();  // the carcass: radius, width, shoulder, facet
  TreadOptions t;
  std::string out = "tire.stl";
  bool json = false;
};

auto tire_geometry(const std::string& tread, const TreadOptions& t, const dem::TireGeometry& carcass) -> dem::TireGeometry {
  if (tread != "slick" && tread != "treaded") raise_field("--tread", tread, "must be slick or treaded");
  if (tread == "slick" && t.grooves > 0) raise_field("--grooves", fmt::format("{}", t.grooves), "needs --tread treaded");
  dem::TireGeometry g = tread == "treaded" ? dem::TireGeometry::treaded() : dem::TireGeometry::slick();
  g.outer_radius = carcass.outer_radius;
  g.width = carcass.width;
  g.shoulder_radius = carcass.shoulder_radius;
  g.max_facet = carcass.max_facet;
  auto set = [](double& field, double given) {
    if (!std::isnan(given)) field = given;
  };
  if (t.grooves >= 0) g.grooves = t.grooves;
  if (t.circ_grooves >= 0) g.circ_grooves = t.circ_grooves;
  set(g.groove_depth, t.groove_depth);
  set(g.groove_width, t.groove_width);
  set(g.draft_deg, t.draft_deg);
  set(g.circ_groove_width, t.circ_groove_width);
  set(g.circ_groove_depth, t.circ_groove_depth);
  dem::validate(g);
  return g;
}

void run_tire(const TireOptions& o) {
  const dem::TireGeometry g = tire_geometry(o.tread, o.t, o.g);
  const dem::TriangleMesh m = dem::make_tire(g);
  dem::write_stl(o.out, m, fmt::format("205/55 R16 {}", o.tread));
  const double v = dem::mesh_volume(m);
  if (o.json) {
    json::Value j;
    j["tread"] = o.tread;
    j["out"] = o.out;
    j["triangles"] = m.triangles.size();
    j["vertices"] = m.vertices.size();
    j["volume_m3"] = v;
    j["outer_radius_m"] = g.outer_radius;
    j["width_m"] = g.width;
    j["grooves"] = g.grooves;
    j["groove_depth_m"] = g.groove_depth;
    j["groove_width_m"] = g.groove_width;
    j["circ_grooves"] = g.circ_grooves;
    j["circ_groove_width_m"] = g.circ_groove_width;
    j["circ_groove_depth_m"] = g.circ_groove_depth;
    fmt::print("{}\n", dump(j));
  } else {
    fmt::print("205/55 R16 {}: {} triangles, {} vertices, volume {:.5f} m^3 -> {}\n", o.tread, m.triangles.size(),
               m.vertices.size(), v, o.out);
  }
}

// --- bin and sweep -------------------------------------------------------------------------------

struct BinOptions {
  std::string tire = "slick";  // slick | treaded | FILE.stl
  double stl_scale = 1.0;
  std::string scale = "default";
  std::string slips = "0.3";
  SlipConvention convention = SlipConvention::terra;  // the bin drives the tire: 0 <= slip < 1, the same in both
  int seeds = 1;
  long long first_seed = 1;
  double speed = std::numeric_limits<double>::quiet_NaN();  // NaN: the scale's
  double load = 1000.0;
  double tire_mass = 20.0;
  // NaN: the scale's (sand_bed.hpp, bin.hpp)
  double rubber_restitution = std::numeric_limits<double>::quiet_NaN();
  double rubber_friction = std::numeric_limits<double>::quiet_NaN();
  double rubber_rolling_friction = std::numeric_limits<double>::quiet_NaN();
  double ramp_time = std::numeric_limits<double>::quiet_NaN();
  double sand_rolling_friction = std::numeric_limits<double>::quiet_NaN();  // NaN: Table 5's
  double bin_length = std::numeric_limits<double>::quiet_NaN();
  double grain_radius = std::numeric_limits<double>::quiet_NaN();  // NaN: the scale's
  int threads = 1;
  std::string out = "bin";
  std::string work;  // the settled beds; default OUT/beds
  bool json = false;
  bool progress = false;
  bool no_plot = false;
  bool sweep = false;
};

auto settings_of(const BinOptions& o) -> dem::BinSettings {
  dem::BinSettings s;
  if (o.scale == "smoke") s = dem::BinSettings::smoke();
  else if (o.scale == "default") s = dem::BinSettings::default_scale();
  else if (o.scale == "seed") s = dem::BinSettings::seed_scale();
  else raise_field("--scale", o.scale, "must be smoke, default or seed");
  if (!std::isnan(o.speed)) s.speed = o.speed;
  // the CLI's names for the library's checks (sand_bed.cpp, bin.cpp name the fields)
  if (!std::isnan(o.rubber_restitution) && !(o.rubber_restitution > 0.0 && o.rubber_restitution <= 1.0))
    raise_field("--rubber-restitution", num(o.rubber_restitution), "must satisfy 0 < e <= 1");
  for (const auto& [name, v] : {std::pair{"--rubber-friction", o.rubber_friction}, std::pair{"--rubber-rolling-friction", o.rubber_rolling_friction},
                                std::pair{"--ramp-time", o.ramp_time}, std::pair{"--sand-rolling-friction", o.sand_rolling_friction}})
    if (!std::isnan(v) && !(v >= 0.0 && std::isfinite(v))) raise_field(name, num(v), "must be >= 0 and finite");
  if (!std::isnan(o.rubber_restitution)) s.sand.rubber_restitution = o.rubber_restitution;
  if (!std::isnan(o.rubber_friction)) s.sand.rubber_static_friction = o.rubber_friction;
  if (!std::isnan(o.rubber_rolling_friction)) s.sand.rubber_rolling_friction = o.rubber_rolling_friction;
  if (!std::isnan(o.ramp_time)) s.drive_ramp_time = o.ramp_time;
  if (!std::isnan(o.sand_rolling_friction)) s.sand.rolling_friction = o.sand_rolling_friction;
  if (!std::isnan(o.bin_length)) {
    // the drive ends as far from the far wall as the scale's does
    if (!(o.bin_length > 0.0 && std::isfinite(o.bin_length))) raise_field("--bin-length", num(o.bin_length), "must be > 0 (m)");
    s.end_x += o.bin_length - s.sand.length;
    s.sand.length = o.bin_length;
  }
  if (!std::isnan(o.grain_radius)) {
    if (!(o.grain_radius > 0.0 && o.grain_radius <= 0.05)) raise_field("--grain-radius", num(o.grain_radius), "must satisfy 0 < R <= 0.05 (m)");
    s.sand.radius = o.grain_radius;
  }
  s.load = o.load;
  s.tire_mass = o.tire_mass;
  return s;
}

// The bed files are named by the scale, and by the grain radius where it is not the scale's.
auto bed_label(const BinOptions& o) -> std::string {
  return std::isnan(o.grain_radius) ? o.scale : fmt::format("{}_R{:.4g}mm", o.scale, 1e3 * o.grain_radius);
}

auto tire_mesh(const BinOptions& o) -> dem::TriangleMesh {
  if (o.tire == "slick") return dem::make_tire(dem::TireGeometry::slick());
  if (o.tire == "treaded") return dem::make_tire(dem::TireGeometry::treaded());
  if (o.tire.size() > 4 && o.tire.substr(o.tire.size() - 4) == ".stl") {
    if (!(o.stl_scale > 0.0 && std::isfinite(o.stl_scale))) raise_field("--stl-scale", num(o.stl_scale), "must be > 0");
    return dem::read_stl(o.tire, o.stl_scale);
  }
  raise_field("--tire", o.tire, "must be slick, treaded or an .stl file (axle along y through the origin, metres)");
}

void check(const BinOptions& o, const std::vector<double>& slips) {
  if (!(o.seeds >= 1 && o.seeds <= 100)) raise_field("--seeds", num(o.seeds), "must satisfy 1 <= seeds <= 100");
  if (!(o.first_seed >= 0 && o.first_seed <= 4000000000LL))
    raise_field("--first-seed", num(static_cast<double>(o.first_seed)), "must satisfy 0 <= seed <= 4e9");
  if (!(o.threads >= 1 && o.threads <= 1024)) raise_field("--threads", num(o.threads), "must satisfy 1 <= threads <= 1024");
  if (slips.empty()) raise_field("--slips", o.slips, "must name at least one slip");
  for (double i : slips)
    if (!(i >= 0.0 && i < 1.0))
      raise_field(o.sweep ? "--slips" : "--slip", num(i),
                  o.convention == SlipConvention::skid
                      ? "must satisfy 0 <= slip < 1 (the soil bin drives the tire; a driven slip is the same in both "
                        "conventions)"
                      : "must satisfy 0 <= slip < 1");
  if (o.out.empty()) raise_field("--out", "''", "must name a directory");
}

// Figures of one run.
void write_run_plots(const std::string& dir, const std::string& title, const dem::BinResult& r, const dem::BinSettings& s) {
  plot::Series dp{"sand on tire, x", {}, {}};
  plot::Series fz{"sand on tire, z", {}, {}};
  plot::Series tq{"drive torque", {}, {}};
  plot::Series sk{"sinkage", {}, {}};
  for (const dem::BinSample& b : r.series) {
    dp.x.push_back(b.t);
    dp.y.push_back(b.force_x);
    fz.x.push_back(b.t);
    fz.y.push_back(b.force_z);
    tq.x.push_back(b.t);
    tq.y.push_back(b.torque);
    sk.x.push_back(b.t);
    sk.y.push_back(1e3 * b.sinkage);
  }
  auto marker = [&](const std::string& label, double t, double lo, double hi) {
    plot::Series m{label, {t, t}, {lo, hi}};
    m.colour = 7;
    m.line_style = 2;
    return m;
  };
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
  plot::write_png(f, (fs::path(dir) / "force.png").string());
  plot::Figure g;
  g.title = title + fmt::format(": sinkage {:.1f} (touch {:.1f}) +- {:.1f} mm, drift {:+.1f} +- {:.1f} mm: {}", 1e3 * r.sinkage_m,
                                1e3 * r.sinkage_touch_m, 1e3 * r.sinkage_sd_m, 1e3 * r.sinkage_drift.drift,
                                1e3 * r.sinkage_drift.drift_ci, r.steady ? "steady" : "NOT STEADY");
  g.xlabel = f.xlabel;
  double smax = 0.0;
  for (double v : sk.y) smax = std::max(smax, v);
  plot::Series skt{"from the touch height", {}, {}};
  skt.colour = 3;
  for (const dem::BinSample& b : r.series) skt.x.push_back(b.t), skt.y.push_back(1e3 * (b.sinkage - (r.reference_z_m - r.touch_z_m)));
  for (double v : skt.y) smax = std::max(smax, v);
  g.panels.push_back({"sinkage [mm]", {sk, skt, marker("steady phase", r.t_steady_s, 0.0, smax)}});
  plot::write_png(g, (fs::path(dir) / "sinkage.png").string());

  // The flow field: arrows along the mean velocity, 1.5 cells long for the fastest cell and
  // √(|v| / v_max) of that for the others (so that the slow zones show their direction).
  const dem::FlowField& fl = r.flow;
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
  plot::write_png(q, (fs::path(dir) / "flow.png").string());
  dem::write_flow_vtk((fs::path(dir) / "flow.vtk").string(), fl);

  // The side view coloured as the seed's Figs. 13 and 17.
  plot::Series above{"above the surface", {}, {}, true};
  plot::Series on{"on it", {}, {}, true};
  plot::Series below{"below it", {}, {}, true};
  above.colour = 1;
  on.colour = 0;
  below.colour = 2;
  for (plot::Series* p : {&above, &on, &below}) p->marker_scale = 0.4;
  // around the tire at the end of the run: from 3 radii behind it to 1 ahead, the top 4 radii of sand
  const double xe = r.series.back().x, ze = r.series.back().z;
  for (const dem::SidePoint& p : r.side) {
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
  plot::write_png(sv, (fs::path(dir) / "side.png").string());

  // The grains' paths as the tire passes (seed Figs. 13 and 17), coloured by where they end.
  if (!r.trajectories.empty()) {
    plot::Series up{"ends above the surface", {}, {}}, level{"ends on it", {}, {}}, down{"ends below it", {}, {}};
    up.colour = 1;
    level.colour = 0;
    down.colour = 2;
    plot::Series start{"start", {}, {}, true};
    start.colour = 7;
    start.marker_scale = 0.35;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo;
    for (const dem::Trajectory& p : r.trajectories) {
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
    plot::write_png(tf, (fs::path(dir) / "trajectories.png").string());
  }
}

using Point = dem::SweepPoint;

// The point's keys, added to j (a point of a sweep's list, or the one point's keys beside the run's).
void add_point(json::Value& j, const Point& p) {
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

auto points_json(const std::vector<Point>& points) -> json::Value {
  json::Value list = json::Value::array();
  for (const Point& p : points) {
    json::Value j;
    add_point(j, p);
    list.push_back(std::move(j));
  }
  return list;
}

// The table of points (terra dem sweep, bin and import).
void print_points(const std::vector<Point>& points) {
  fmt::print("{:>6} {:>18} {:>18} {:>16} {:>14} {:>13} {}\n", "slip", "drawbar pull [N]", "vertical [N]", "torque [N m]",
             "sinkage [mm]", "touch [mm]", "steady");
  for (const Point& p : points)
    fmt::print("{:>6.3f} {:>10.1f} +- {:<5.1f} {:>10.1f} +- {:<5.1f} {:>8.1f} +- {:<5.1f} {:>6.1f} +- {:<5.1f} {:>13.1f} {}\n", p.slip,
               p.drawbar_pull_N, p.drawbar_pull_sd_N, p.vertical_force_N, p.vertical_force_sd_N, p.torque_Nm, p.torque_sd_Nm,
               1e3 * p.sinkage_m, 1e3 * p.sinkage_sd_m, 1e3 * p.sinkage_touch_m, p.steady ? "yes" : "NOT STEADY");
}

// The sweep's figure: pull, torque and sinkage against slip, +- sd, the points not steady marked.
void write_sweep_plot(const std::vector<Point>& points, const std::string& title, int seeds, const std::string& path) {
  plot::Series dp{"drawbar pull", {}, {}}, t{"drive torque", {}, {}}, z{"sinkage", {}, {}};
  plot::Series dpe{"+- sd", {}, {}, true}, te{"+- sd", {}, {}, true}, ze{"+- sd", {}, {}, true};
  for (const Point& p : points) {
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
  for (const Point& p : points)
    if (!p.steady) {
      dpn.x.push_back(p.slip), dpn.y.push_back(p.drawbar_pull_N);
      tn.x.push_back(p.slip), tn.y.push_back(p.torque_Nm);
      zn.x.push_back(p.slip), zn.y.push_back(1e3 * p.sinkage_m);
    }
  for (plot::Series* e : {&dpn, &tn, &zn}) e->colour = 1, e->marker_scale = 1.4;
  plot::Series zt{"sinkage from the touch height", {}, {}};
  zt.colour = 3;
  for (const Point& p : points) zt.x.push_back(p.slip), zt.y.push_back(1e3 * p.sinkage_touch_m);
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
  plot::write_png(f, path);
}

auto run_json(double slip, std::uint64_t seed, const dem::BinResult& r) -> json::Value {
  json::Value j;
  j["slip"] = slip;
  j["seed"] = seed;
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

// The keys before the points' (terra dem bin, sweep and import).
auto common_json(const BinOptions& o, const dem::BinSettings& base, std::size_t particles, double seconds, json::Value runs)
    -> json::Value {
  json::Value j;
  j["tire"] = o.tire;
  j["scale"] = o.scale;
  j["load_N"] = base.load;
  j["speed_m_s"] = base.speed;
  j["tire_mass_kg"] = base.tire_mass;
  j["particles"] = particles;
  j["grain_radius_m"] = base.sand.radius;
  j["bin_m"] = {base.sand.length, base.sand.width, base.sand.depth};
  j["steady_from"] = base.steady_from;
  j["drive_ramp_time_s"] = base.drive_ramp_time;
  json::Value rubber;
  rubber["restitution"] = base.sand.rubber_restitution;
  rubber["static_friction"] = base.sand.rubber_static_friction;
  rubber["rolling_friction"] = base.sand.rubber_rolling_friction;
  j["rubber"] = std::move(rubber);
  j["seconds"] = seconds;
  j["runs"] = std::move(runs);
  return j;
}

void run_bin_cli(const BinOptions& o) {
  const std::vector<double> slips = o.sweep ? parse_range(o.slips, "--slips") : parse_list(o.slips, "--slip");
  check(o, slips);
  dem::SweepSpec spec;
  spec.base = settings_of(o);
  dem::validate(spec.base);
  spec.tire = tire_mesh(o);
  spec.tire_name = o.tire;
  spec.scale = bed_label(o);
  spec.slips = slips;
  spec.seeds = o.seeds;
  spec.first_seed = static_cast<std::uint64_t>(o.first_seed);
  spec.threads = static_cast<std::size_t>(o.threads);
  spec.out = o.out;
  spec.resume = o.sweep;
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec || !fs::is_directory(o.out)) raise_field("--out", o.out, "must be a directory that can be created");
  spec.work = o.work.empty() ? (fs::path(o.out) / "beds").string() : o.work;
  fs::create_directories(spec.work, ec);
  if (ec || !fs::is_directory(spec.work)) raise_field("--work", spec.work, "must be a directory that can be created");
  const dem::BinSettings& base = spec.base;

  Progress line(o.progress);
  dem::SweepHooks hooks;
  hooks.progress = [&](std::string_view what, std::size_t done, std::size_t total) {
    line.say(fmt::format("{} ({} of {} points done, {:.0f} s)", what, done, total, line.seconds()));
  };
  if (o.sweep && !o.no_plot)
    hooks.finished = [&](const dem::SweepRun& r) {
      // Each point's figures (force, sinkage, flow field, side view) and its flow VTK, before
      // the point counts as done (the library calls this one run at a time: PLplot is one state).
      const std::string dir = (fs::path(o.out) / fmt::format("slip{}_seed{}", dem::slip_tag(r.job.slip), r.job.seed)).string();
      fs::create_directories(dir);
      write_run_plots(dir, fmt::format("205/55 R16 {} ({} scale), slip {}, seed {}", o.tire, o.scale, r.job.slip, r.job.seed),
                      r.result, r.settings);
    };
  const dem::SweepResult res = dem::run_sweep(spec, hooks);
  line.clear();
  const std::vector<dem::SweepRun>& runs = res.runs;
  const std::vector<Point>& points = res.points;

  const std::string title = fmt::format("205/55 R16 {} on bin sand ({} scale), {} N, {} m/s", o.tire, o.scale, base.load, base.speed);
  if (!o.no_plot && !o.sweep && !runs.empty())
    write_run_plots(o.out, fmt::format("{}, slip {}", title, runs[0].job.slip), runs[0].result, base);
  if (!o.sweep && !runs.empty()) {
    dem::write_vtk((fs::path(o.out) / "final.vtk").string(), runs[0].result.final_particles, runs[0].result.final_ids,
                   runs[0].result.t_end_s);
    dem::write_stl((fs::path(o.out) / "tire_final.stl").string(), runs[0].result.final_tire, "tire at the end of the run");
  }
  if (o.sweep && !o.no_plot) write_sweep_plot(points, title, o.seeds, (fs::path(o.out) / "sweep.png").string());

  const double seconds = line.seconds();
  if (o.json) {
    json::Value list = json::Value::array();
    for (const dem::SweepRun& run : runs) list.push_back(run_json(run.job.slip, run.job.seed, run.result));
    json::Value j = common_json(o, base, res.particles, seconds, std::move(list));
    if (o.sweep) {
      j["resumed_points"] = res.resumed;
      j["points"] = points_json(points);
    } else {
      add_point(j, points[0]);
    }
    fmt::print("{}\n", dump(j));
    return;
  }
  fmt::print("# dem {} (seed 5.1): {}; {} spheres of R {} mm; {} seed{}; {:.0f} s\n", o.sweep ? "sweep" : "bin", title,
             res.particles, 1e3 * base.sand.radius, o.seeds, o.seeds > 1 ? "s" : "", seconds);
  fmt::print("# sand-rubber e {} mus {} mur {}; drive ramp {} s; sinkage from the mean surface + r and (touch) from the "
             "centre height of first contact\n",
             base.sand.rubber_restitution, base.sand.rubber_static_friction, base.sand.rubber_rolling_friction,
             base.drive_ramp_time);
  print_points(points);
  if (o.seeds == 1)
    for (const dem::SweepRun& run : runs) {
      const dem::BinResult& r = run.result;
      fmt::print("# slip {} seed {}: drift over the steady window: pull {:+.1f} N (95 % +- {:.1f}), sinkage {:+.2f} mm "
                 "(95 % +- {:.2f}): {}\n",
                 run.job.slip, run.job.seed, r.pull_drift.drift, r.pull_drift.drift_ci, 1e3 * r.sinkage_drift.drift,
                 1e3 * r.sinkage_drift.drift_ci, r.steady ? "steady" : "NOT STEADY");
    }
  if (res.resumed > 0) fmt::print("({} points from {})\n", res.resumed, res.store);
  fmt::print("wrote {}\n", o.out);
}

void add_bin_options(CLI::App* c, const std::shared_ptr<BinOptions>& b) {
  add_slip_convention(*c, b->convention);
  c->add_option("--tire", b->tire, "slick, treaded (P4x66: 4 circumferential grooves 10 mm and 66 lateral 6 mm wide, 8 mm deep), or FILE.stl (axle along y through the origin)")
      ->capture_default_str();
  c->add_option("--stl-scale", b->stl_scale, "Scale of the STL's coordinates to metres (0.001 for millimetres)")->capture_default_str();
  c->add_option("--scale", b->scale, "smoke (CI), default (minutes a point on 2 cores) or seed (the seed's 5 m bin of R 2 mm)")
      ->capture_default_str();
  c->add_option("--seeds", b->seeds, "Repetitions with different beds: seeds first-seed, first-seed + 1, ...")->capture_default_str();
  c->add_option("--first-seed", b->first_seed, "Seed of the first bed")->capture_default_str();
  c->add_option("--speed", b->speed, "Forward speed v, m/s (default: the scale's; the seed used 5)");
  c->add_option("--load", b->load, "Vertical load W on the sand, N (the seed: 1000)")->capture_default_str();
  c->add_option("--tire-mass", b->tire_mass, "Tire mass, kg (W - m g is applied at the axle)")->capture_default_str();
  const dem::SandBedSettings d;
  c->add_option("--rubber-friction", b->rubber_friction,
                fmt::format("Sand-rubber static friction (default {}: calibrated on the slick tire's pull at the default scale, validation/dem/bin)", d.rubber_static_friction));
  c->add_option("--rubber-restitution", b->rubber_restitution, fmt::format("Sand-rubber restitution (default {})", d.rubber_restitution));
  c->add_option("--rubber-rolling-friction", b->rubber_rolling_friction,
                fmt::format("Sand-rubber rolling friction (default {})", d.rubber_rolling_friction));
  c->add_option("--sand-rolling-friction", b->sand_rolling_friction,
                fmt::format("Sand-sand rolling friction (default {}, Table 5; another value settles another bed)", d.rolling_friction));
  c->add_option("--ramp-time", b->ramp_time,
                fmt::format("Time over which speed and spin rise from rest, s (default {}; 0: at once)", dem::BinSettings{}.drive_ramp_time));
  c->add_option("--bin-length", b->bin_length, "Bin length, m (default: the scale's; the drive ends as far from the far wall)");
  c->add_option("--grain-radius", b->grain_radius,
                "Mean sand grain radius R, m (default: the scale's, 0.006 at the default scale; another value settles another bed, ~R^-3 spheres)");
  c->add_option("--threads", b->threads, "Threads: points (and beds) run in parallel, the rest inside each run")->capture_default_str();
  c->add_option("--out", b->out, "Output directory (CSV series, PNGs, VTK; a sweep's point store)")->capture_default_str();
  c->add_option("--work", b->work, "Directory of the settled beds (default OUT/beds); beds are reused across runs");
  c->add_flag("--json", b->json, "Print one JSON object (the _sd twins: over seeds, or the steady samples' for one seed)");
  c->add_flag("--no-plot", b->no_plot, "Do not write PNGs");
  c->add_flag("--progress", b->progress, "Progress lines on stderr even when it is not a terminal");
}


// --- LIGGGHTS export and import ------------------------------------------------------------------

struct ExportOptions {
  BinOptions b;
  std::string engine = "liggghts";
  std::string experiment = "bin";
  bool json = false;
};

auto num_or_none(double v) -> std::string { return std::isnan(v) ? "none" : fmt::format("{:.17g}", v); }

void check_engine(const std::string& engine) {
  if (engine != "liggghts") raise_field("--engine", engine, "must be liggghts");
}

void run_export(ExportOptions& e) {
  check_engine(e.engine);
  BinOptions& o = e.b;
  if (o.out.empty()) raise_field("--out", "''", "must name a directory");
  if (o.seeds != 1) raise_field("--seeds", num(o.seeds), "must be 1 (one deck, one bed)");
  if (!(o.first_seed >= 0 && o.first_seed <= 4000000000LL))
    raise_field("--first-seed", num(static_cast<double>(o.first_seed)), "must satisfy 0 <= seed <= 4e9");
  if (!(o.threads >= 1 && o.threads <= 1024)) raise_field("--threads", num(o.threads), "must satisfy 1 <= threads <= 1024");
  const auto seed = static_cast<std::uint64_t>(o.first_seed);
  if (e.experiment == "repose") {
    dem::ReposeSettings rs;
    if (o.scale == "smoke" || o.scale == "coarse") rs = dem::ReposeSettings::coarse();
    else if (o.scale != "default" && o.scale != "seed") raise_field("--scale", o.scale, "must be smoke or coarse (the CI-sized test), default or seed (the seed's)");
    const dem::LiggghtsExport x = dem::export_liggghts_repose(rs, seed, o.out, {{"scale", o.scale}});
    if (e.json) {
      json::Value j;
      j["engine"] = "liggghts";
      j["experiment"] = "repose";
      j["out"] = o.out;
      j["particles"] = x.particles;
      j["time_step_s"] = x.time_step_s;
      fmt::print("{}\n", dump(j));
    } else {
      fmt::print("LIGGGHTS repose deck: {} spheres, dt {:.4g} s -> {}/in.repose (run: {}/run.sh [RANKS])\n", x.particles,
                 x.time_step_s, o.out, o.out);
    }
    return;
  }
  if (e.experiment != "bin") raise_field("--experiment", e.experiment, "must be bin or repose");
  const std::vector<double> slips = parse_list(o.slips, "--slip");
  if (slips.size() != 1) raise_field("--slip", o.slips, "must be one slip (one deck per point)");
  if (!(slips[0] >= 0.0 && slips[0] < 1.0)) raise_field("--slip", num(slips[0]), "must satisfy 0 <= slip < 1");
  dem::BinSettings s = settings_of(o);
  s.slip = slips[0];
  s.sand.threads = o.threads;
  dem::validate(s);
  const dem::TriangleMesh tire = tire_mesh(o);
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec || !fs::is_directory(o.out)) raise_field("--out", o.out, "must be a directory that can be created");
  dem::LiggghtsBinSource src;
  src.tire = &tire;
  dem::SettledBed bed;
  if (o.scale != "seed") {
    // terra's own bed (cached as terra dem bin caches it), so that both codes start from the same grains
    const std::string work = o.work.empty() ? (fs::path(o.out) / "beds").string() : o.work;
    fs::create_directories(work, ec);
    if (ec || !fs::is_directory(work)) raise_field("--work", work, "must be a directory that can be created");
    const bool tty = isatty(fileno(stderr)) != 0;
    bed = dem::settle_bed(s.sand, seed, (fs::path(work) / fmt::format("bed_{}_seed{}.ckpt", bed_label(o), seed)).string(),
                          [&](std::string_view stage, double t) {
                            if (o.progress || tty) fmt::print(stderr, "dem export: bed seed {} {} t = {:.3f} s\n", seed, stage, t);
                          });
    src.bed = &bed;
  }
  src.meta = {{"tire", o.tire},
              {"stl_scale", fmt::format("{:.17g}", o.stl_scale)},
              {"scale", o.scale},
              {"slip", fmt::format("{:.17g}", s.slip)},
              {"seed", fmt::format("{}", seed)},
              {"speed", num_or_none(o.speed)},
              {"load", fmt::format("{:.17g}", o.load)},
              {"tire_mass", fmt::format("{:.17g}", o.tire_mass)},
              {"rubber_restitution", num_or_none(o.rubber_restitution)},
              {"rubber_friction", num_or_none(o.rubber_friction)},
              {"rubber_rolling_friction", num_or_none(o.rubber_rolling_friction)},
              {"ramp_time", num_or_none(o.ramp_time)},
              {"sand_rolling_friction", num_or_none(o.sand_rolling_friction)},
              {"bin_length", num_or_none(o.bin_length)}};
  const dem::LiggghtsExport x = dem::export_liggghts_bin(s, src, o.out);
  if (e.json) {
    json::Value j;
    j["engine"] = "liggghts";
    j["experiment"] = "bin";
    j["out"] = o.out;
    j["tire"] = o.tire;
    j["scale"] = o.scale;
    j["slip"] = s.slip;
    j["particles"] = x.particles;
    j["time_step_s"] = x.time_step_s;
    j["drive_steps"] = x.drive_steps;
    j["bed_settled_by"] = src.bed ? "terra" : "liggghts";
    fmt::print("{}\n", dump(j));
  } else {
    fmt::print("LIGGGHTS soil-bin deck: {} spheres ({}), dt {:.4g} s, {} drive steps -> {}/in.bin (run: {}/run.sh [RANKS])\n",
               x.particles, src.bed ? "terra's settled bed" : "placed and settled by LIGGGHTS", x.time_step_s, x.drive_steps, o.out,
               o.out);
  }
}

struct ImportOptions {
  std::string engine = "liggghts";
  std::vector<std::string> dirs;
  std::string out;  // sweep.csv; default DIR/sweep.csv of the first DIR
  bool json = false;
};

void run_import(const ImportOptions& io) {
  check_engine(io.engine);
  if (io.dirs.empty()) raise_field("DIR", "none", "name at least one exported run's directory");
  const auto t0 = std::chrono::steady_clock::now();
  // the first run's experiment says which import (the library checks every directory)
  if (!fs::is_directory(io.dirs[0])) raise_field("DIR", io.dirs[0], "must be a directory (an exported and run deck)");
  const std::string meta0 = (fs::path(io.dirs[0]) / "terra.meta").string();
  const std::map<std::string, std::string> first = dem::read_key_values(meta0);
  const std::string experiment = dem::meta_text(first, "experiment", meta0);
  if (experiment == "repose") {
    if (io.dirs.size() != 1) raise_field("DIR", fmt::format("{} directories", io.dirs.size()), "a repose import reads one");
    const std::string sc = dem::meta_text(first, "scale", meta0);
    const dem::ReposeSettings rs = (sc == "smoke" || sc == "coarse") ? dem::ReposeSettings::coarse() : dem::ReposeSettings{};
    const dem::ReposeResult r = dem::import_liggghts_repose(rs, io.dirs[0]);
    if (io.json) {
      json::Value j;
      j["engine"] = "liggghts";
      j["experiment"] = "repose";
      j["scale"] = sc;
      j["particles"] = r.particles;
      j["silhouette_angle_mean_deg"] = r.silhouette_angle_deg;
      j["silhouette_angle_sd_deg"] = r.silhouette_angle_sd_deg;
      j["wall_seconds"] = r.wall_seconds;
      fmt::print("{}\n", dump(j));
    } else {
      fmt::print("LIGGGHTS repose ({} scale): {} spheres, side silhouette {:.3f} +- {:.3f} deg (4 views, 8 flanks)\n", sc, r.particles,
                 r.silhouette_angle_deg, r.silhouette_angle_sd_deg);
    }
    return;
  }
  if (experiment != "bin") raise_field("experiment", experiment, "must be bin or repose", meta0);
  // each run's settings from its terra.meta: the options export wrote there, read as this command reads them
  auto read = [](const std::map<std::string, std::string>& m, const std::string& mp) {
    BinOptions ok;
    ok.tire = dem::meta_text(m, "tire", mp);
    ok.scale = dem::meta_text(m, "scale", mp);
    ok.speed = dem::meta_number(m, "speed", mp);
    ok.load = dem::meta_number(m, "load", mp);
    ok.tire_mass = dem::meta_number(m, "tire_mass", mp);
    ok.rubber_restitution = dem::meta_number(m, "rubber_restitution", mp);
    ok.rubber_friction = dem::meta_number(m, "rubber_friction", mp);
    ok.rubber_rolling_friction = dem::meta_number(m, "rubber_rolling_friction", mp);
    ok.ramp_time = dem::meta_number(m, "ramp_time", mp);
    ok.sand_rolling_friction = dem::meta_number(m, "sand_rolling_friction", mp);
    ok.bin_length = dem::meta_number(m, "bin_length", mp);
    return dem::LiggghtsRunMeta{settings_of(ok), ok.tire, ok.scale};
  };
  const std::string csv_path = io.out.empty() ? (fs::path(io.dirs[0]) / "sweep.csv").string() : io.out;
  const dem::LiggghtsSweepImport im = dem::import_liggghts_sweep(io.dirs, read, csv_path);
  BinOptions o;
  o.tire = im.tire;
  o.scale = im.scale;
  const std::vector<Point>& points = im.points;
  const dem::BinSettings& base = im.base;
  const std::size_t particles = im.particles;
  const std::vector<dem::SweepJob>& jobs = im.jobs;
  const std::vector<dem::BinResult>& results = im.results;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (io.json) {
    json::Value runs = json::Value::array();
    for (std::size_t k = 0; k < jobs.size(); ++k) runs.push_back(run_json(jobs[k].slip, jobs[k].seed, results[k]));
    json::Value j = common_json(o, base, particles, seconds, std::move(runs));
    if (points.size() == 1) {
      add_point(j, points[0]);
    } else {
      j["resumed_points"] = 0;
      j["points"] = points_json(points);
    }
    fmt::print("{}\n", dump(j));
    return;
  }
  fmt::print("# dem import (LIGGGHTS): 205/55 R16 {} on bin sand ({} scale), {} N; {} spheres\n", o.tire, o.scale, base.load, particles);
  print_points(points);
  fmt::print("wrote {}\n", csv_path);
}

}  // namespace

void setup_dem_bin(CLI::App& dem) {
  auto t = std::make_shared<TireOptions>();
  CLI::App* tc = dem.add_subcommand("tire", "Write the rigid 205/55 R16 tire (slick or treaded) as binary STL");
  tc->add_option("--tread", t->tread, "slick or treaded")->capture_default_str();
  // Defaults shown are treaded()'s (the calibrated P4x66); a slick has no grooves unless given.
  const dem::TireGeometry tg = dem::TireGeometry::treaded();
  tc->add_option("--grooves", t->t.grooves, fmt::format("Transverse (lateral) grooves around (treaded; default {})", tg.grooves));
  tc->add_option("--groove-depth", t->t.groove_depth, fmt::format("Groove depth, m (treaded default {})", tg.groove_depth));
  tc->add_option("--groove-width", t->t.groove_width, fmt::format("Groove width at the tread surface, m (treaded default {})", tg.groove_width));
  tc->add_option("--draft", t->t.draft_deg, fmt::format("Groove wall lean from the radial, degrees (default {})", tg.draft_deg));
  tc->add_option("--circ-grooves", t->t.circ_grooves,
                 fmt::format("Circumferential grooves across the crown (treaded default {}; 0: transverse grooves alone)", tg.circ_grooves));
  tc->add_option("--circ-groove-width", t->t.circ_groove_width,
                 fmt::format("Circumferential groove width at the surface, m (treaded default {})", tg.circ_groove_width));
  tc->add_option("--circ-groove-depth", t->t.circ_groove_depth,
                 fmt::format("Circumferential groove depth, m (treaded default {})", tg.circ_groove_depth));
  tc->add_option("--outer-radius", t->g.outer_radius, "Outer radius, m")->capture_default_str();
  tc->add_option("--width", t->g.width, "Width, m")->capture_default_str();
  tc->add_option("--shoulder-radius", t->g.shoulder_radius, "Shoulder rounding radius, m")->capture_default_str();
  tc->add_option("--facet", t->g.max_facet, "Largest facet edge along the tread, m")->capture_default_str();
  tc->add_option("--out", t->out, "The STL file")->capture_default_str();
  tc->add_flag("--json", t->json, "Print one JSON object");
  tc->callback([t] { run_tire(*t); });

  auto b = std::make_shared<BinOptions>();
  CLI::App* bc = dem.add_subcommand("bin", "The seed's soil-bin test at one slip: drawbar pull, vertical force, torque, sinkage, sand flow");
  bc->add_option("--slip", b->slips, "Slip i = 1 - v / (omega r), 0 <= i < 1")->capture_default_str();
  add_bin_options(bc, b);
  bc->callback([b] { run_bin_cli(*b); });

  auto s = std::make_shared<BinOptions>();
  s->sweep = true;
  s->slips = "0:0.6:0.1";
  s->out = "sweep";
  CLI::App* sc = dem.add_subcommand("sweep", "The soil-bin test over slips; resumes where it stopped (OUT/points.csv)");
  sc->add_option("--slips", s->slips, "START:STOP:STEP or one slip")->capture_default_str();
  add_bin_options(sc, s);
  sc->callback([s] { run_bin_cli(*s); });

  auto x = std::make_shared<ExportOptions>();
  x->b.out = "liggghts";
  CLI::App* xc = dem.add_subcommand("export", "Write the soil bin (or the repose test) as a LIGGGHTS input deck with run.sh and a Slurm job");
  xc->add_option("--engine", x->engine, "The DEM code: liggghts")->capture_default_str();
  xc->add_option("--experiment", x->experiment, "bin or repose")->capture_default_str();
  xc->add_option("--slip", x->b.slips, "Slip i = 1 - v / (omega r), 0 <= i < 1")->capture_default_str();
  add_bin_options(xc, std::shared_ptr<BinOptions>(x, &x->b));
  xc->callback([x] {
    x->json = x->b.json;
    run_export(*x);
  });

  auto im = std::make_shared<ImportOptions>();
  CLI::App* ic = dem.add_subcommand("import", "Read exported and run LIGGGHTS decks back: the point rows, sweep.csv, the JSON of terra dem bin");
  ic->add_option("--engine", im->engine, "The DEM code: liggghts")->capture_default_str();
  ic->add_option("dirs", im->dirs, "The runs' directories (one point each)")->required();
  ic->add_option("--out", im->out, "The sweep CSV (default DIR/sweep.csv of the first DIR; points.csv beside it)");
  ic->add_flag("--json", im->json, "Print one JSON object (the keys of terra dem bin --json)");
  ic->callback([im] { run_import(*im); });
}

}  // namespace terra::cli
