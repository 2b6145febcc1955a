// LIGGGHTS decks and their read-back (liggghts.hpp).
#include "terra/dem/liggghts.hpp"
#include "terra/dem/bin_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "common/json.hpp"
#include "terra/dem/bed_io.hpp"
#include "terra/dem/engine.hpp"
#include "terra/dem/integrator.hpp"
#include "terra/dem/sand_bed.hpp"
#include "terra/core/scalar.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::dem {

namespace {

namespace fs = std::filesystem;
constexpr double gravity = standard_gravity;  // terra/core/scalar.hpp

auto num(double v) -> std::string { return fmt::format("{}", v); }
auto g17(double v) -> std::string { return fmt::format("{:.17g}", v); }

void write_file(const fs::path& path, const std::string& text, bool executable = false) {
  runtime::write_durably(path.string(), text);
  std::error_code ec;
  if (executable)
    fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add, ec);
}

void make_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) raise_field("out", dir, "must be a directory that can be created");
}

// The 4 × 4 peratomtypepair matrix of a symmetric table (row-major, LIGGGHTS' order).
auto pair_matrix(const std::array<std::array<double, 4>, 4>& m) -> std::string {
  std::string s;
  for (const auto& row : m)
    for (double v : row) s += fmt::format(" {}", v);
  return s;
}

// Sand (1), steel (2), rubber (3), the ghost (4: contacts off; the sand's constants so that
// LIGGGHTS' checks pass).
struct Types {
  std::array<double, 4> E, nu;
  std::array<std::array<double, 4>, 4> e, mu, mur;
};

auto bin_types(const SandBedSettings& s) -> Types {
  Types t{};
  t.E = {s.youngs_modulus, s.wall_youngs_modulus, s.rubber_youngs_modulus, s.youngs_modulus};
  t.nu = {s.poisson, s.wall_poisson, s.rubber_poisson, s.poisson};
  auto fill = [](std::array<std::array<double, 4>, 4>& m, double ss, double sw, double sr) {
    // the steel–rubber and wall–wall pairs never touch; given the sand–wall values
    const double v[4][4] = {{ss, sw, sr, ss}, {sw, sw, sr, sw}, {sr, sr, sr, sr}, {ss, sw, sr, ss}};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) m[i][j] = v[i][j];
  };
  fill(t.e, s.restitution, s.wall_restitution, s.rubber_restitution);
  fill(t.mu, s.static_friction, s.wall_static_friction, s.rubber_static_friction);
  fill(t.mur, s.rolling_friction, s.wall_rolling_friction, s.rubber_rolling_friction);
  return t;
}

auto torsion_word(bool torsion) -> const char* { return torsion ? "on" : "off"; }

auto rolling_note(bool torsion) -> std::string {
  return fmt::format(
      "# Rolling friction: LIGGGHTS' constant directional torque model (rolling_friction cdt), the law terra\n"
      "# ran (--rolling-law cdt{}): the torque mu_r F_n R* along the RELATIVE angular velocity w_i - w_j,\n"
      "# R* = R_i R_j / (R_i + R_j) between spheres and R_i on a wall, F_n = k_n delta_n the elastic normal\n"
      "# force, equal and opposite on the two bodies; torsionTorque {}: the spin about the normal {}.\n",
      torsion ? " --rolling-torsion" : "", torsion_word(torsion),
      torsion ? "is braked too" : "is left out (the direction is taken from the whole w, then its normal part removed)");
}

auto material_block(const Types& t, const std::string& what, bool torsion) -> std::string {
  std::string o;
  o += fmt::format("# Materials (atom types): {}\n", what);
  o += fmt::format("fix m1 all property/global youngsModulus peratomtype {} {} {} {}\n", num(t.E[0]), num(t.E[1]), num(t.E[2]), num(t.E[3]));
  o += fmt::format("fix m2 all property/global poissonsRatio peratomtype {} {} {} {}\n", num(t.nu[0]), num(t.nu[1]), num(t.nu[2]), num(t.nu[3]));
  o += "# Restitution e (the damping of Hertz–Mindlin from e as EDEM and terra: beta = ln e / sqrt(ln^2 e + pi^2)),\n"
       "# static friction mu_s, rolling friction mu_r, per pair (row-major over the 4 types)\n";
  o += "fix m3 all property/global coefficientRestitution peratomtypepair 4" + pair_matrix(t.e) + "\n";
  o += "fix m4 all property/global coefficientFriction peratomtypepair 4" + pair_matrix(t.mu) + "\n";
  o += "fix m5 all property/global coefficientRollingFriction peratomtypepair 4" + pair_matrix(t.mur) + "\n";
  o += rolling_note(torsion);
  o += fmt::format("pair_style gran model hertz tangential history rolling_friction cdt torsionTorque {}\npair_coeff * *\n",
                   torsion_word(torsion));
  return o;
}

auto run_sh(const std::string& deck) -> std::string {
  return fmt::format(
      "#!/bin/sh\n"
      "# Run the deck in this directory on RANKS MPI ranks (default 2): ./run.sh [RANKS]\n"
      "# Writes log.liggghts, monitor.txt and stages.txt here; read back with\n"
      "#   terra dem import --engine liggghts DIR [--json]\n"
      "set -eu\n"
      "cd \"$(dirname \"$0\")\"\n"
      "ranks=${{1:-2}}\n"
      "rm -f monitor.txt stages.txt\n"
      "start=$(date +%s)\n"
      "mpirun -np \"$ranks\" liggghts -in {} -log log.liggghts\n"
      "end=$(date +%s)\n"
      "echo \"wall_seconds $((end - start))\" >> stages.txt\n"
      "echo \"ranks $ranks\" >> stages.txt\n",
      deck);
}

auto job_slurm(const std::string& name, int tasks, const std::string& hours) -> std::string {
  return fmt::format(
      "#!/bin/bash\n"
      "# A cluster job for this deck (Slurm): sbatch job.slurm from this directory. Set the task count\n"
      "# and the time from the README's measured cost per point (core-hours / tasks, with margin).\n"
      "#SBATCH --job-name=terra-{}\n"
      "#SBATCH --ntasks={}\n"
      "#SBATCH --time={}\n"
      "#SBATCH --output=slurm-%j.out\n"
      "# module load liggghts openmpi   # as the site provides them\n"
      "cd \"$SLURM_SUBMIT_DIR\"\n"
      "./run.sh \"$SLURM_NTASKS\"\n",
      name, tasks, hours);
}

// DIR/in.EXPERIMENT, DIR/run.sh [RANKS] and a Slurm job for it (TASKS ranks, HOURS wall time).
void write_deck(const fs::path& d, const std::string& experiment, const std::string& deck, int tasks,
                const std::string& hours, LiggghtsExport& out) {
  const std::string name = "in." + experiment;
  write_file(d / name, deck);
  write_file(d / "run.sh", run_sh(name), true);
  write_file(d / "job.slurm", job_slurm(experiment, tasks, hours), true);
  for (const std::string& f : {name, std::string("run.sh"), std::string("job.slurm")}) out.files.push_back(f);
}

auto meta_file_text(const std::map<std::string, std::string>& meta) -> std::string {
  std::string s = "# terra dem export: what terra dem import needs to read this run back\n";
  for (const auto& [k, v] : meta) s += k + " " + v + "\n";
  return s;
}

// The stage loops run `run N pre no post no`; a fix defined or removed between them needs a set-up
// run (`run 0 post no`) first: LIGGGHTS fails otherwise (MultiNodeMesh::decide_rebuild).
// `if` guards of the stage loops: a loop variable of at most n passes.
auto loop_guard(const std::string& var, std::uint64_t n) -> std::string { return fmt::format("variable {} loop {}\n", var, n); }

}  // namespace

// LIGGGHTS has the cdt law and not Eq. 26, and its own tangential cap: a run of other choices is
// not exported (never a deck of other physics in silence); a cdt run is written with terra's
// torsion flag.
void check_liggghts_law(const ContactChoice& c) {
  if (c.rolling != RollingLaw::cdt)
    raise_field("rolling_law", rolling_law_name(c.rolling),
                "has no LIGGGHTS counterpart (LIGGGHTS 3.8's rolling_friction cdt brakes the relative spin with R*; "
                "the paper's Eq. 26 brakes each body's own spin with its own radius): export a run of --rolling-law cdt "
                "--tangential-cap liggghts");
  if (c.tangential != TangentialCap::liggghts)
    raise_field("tangential_cap", tangential_cap_name(c.tangential),
                "is not LIGGGHTS' (its tangential history model caps the spring alone at mu_s |F_n| and drops the "
                "damping while sliding): export a run of --tangential-cap liggghts");
}

void write_ascii_stl(const std::string& path, const TriangleMesh& m, const std::string& solid_name) {
  std::string o = "solid " + solid_name + "\n";
  for (const auto& t : m.triangles) {
    const Vec3& a = m.vertices[t[0]];
    const Vec3& b = m.vertices[t[1]];
    const Vec3& c = m.vertices[t[2]];
    const Vec3 u = b - a, v = c - a;
    Vec3 n{u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
    const double l = std::sqrt(norm2(n));
    if (l > 0.0) n = (1.0 / l) * n;
    o += fmt::format(" facet normal {:.9g} {:.9g} {:.9g}\n  outer loop\n", n.x, n.y, n.z);
    for (const Vec3* p : {&a, &b, &c}) o += fmt::format("   vertex {:.12g} {:.12g} {:.12g}\n", p->x, p->y, p->z);
    o += "  endloop\n endfacet\n";
  }
  o += "endsolid " + solid_name + "\n";
  write_file(path, o);
}

auto export_liggghts_bin(const BinSettings& s, const LiggghtsBinSource& src, const std::string& dir) -> LiggghtsExport {
  validate(s);
  check_liggghts_law(s.sand.contact);
  if (src.tire == nullptr || src.tire->triangles.empty()) raise_field("tire", "0 triangles", "must be a closed mesh");
  const TriangleMesh& tire = *src.tire;
  const double r = tire_outer_radius(tire);
  if (!(r > 0.0 && r < 0.5 * s.sand.length)) raise_field("tire radius", num(r), "must be > 0 and < half the bin length");
  const double hw = tire_half_width(tire);
  if (!(hw < 0.5 * s.sand.width)) raise_field("tire width", num(2.0 * hw), fmt::format("must be < the bin width {} m", s.sand.width));
  make_dir(dir);
  const fs::path d(dir);
  LiggghtsExport out;
  const SandBedSettings& sb = s.sand;
  const double omega = s.speed / ((1.0 - s.slip) * r);

  // The bed, the time step and the tire's start.
  ParticleStore bed;
  std::vector<std::uint32_t> ids;
  double surface = 0.0;
  if (src.bed != nullptr) {
    Engine e = make_bin_engine(sb);
    e.load_checkpoint(src.bed->checkpoint);
    bed = e.particles();
    ids.assign(e.ids().begin(), e.ids().end());
    surface = sand_surface_height(bed, sb);
    out.time_step_s = src.bed->time_step_s;
    out.tire_start_z_m = tire_start_height(bed, s.start_x, r, hw, surface + r);
  } else {
    if (sb.radius_spread != 0.0)
      raise_field("radius spread", num(sb.radius_spread), "must be 0 when LIGGGHTS settles the bed (the paper's monodisperse sand)");
    // the Rayleigh step of the smallest sphere, as settle_bed takes it
    out.time_step_s = sb.rayleigh_fraction * rayleigh_time(sb.radius * (1.0 - sb.radius_spread), sb.density, sb.youngs_modulus, sb.poisson);
  }
  out.particles = src.bed != nullptr ? bed.size() : sand_bed_count(sb);
  // Without a terra bed: a jittered simple cubic lattice at terra's fill fraction (stage 1a below).
  const double lat = std::cbrt(4.0 / 3.0 * std::numbers::pi * std::pow(sb.radius, 3) / sand_fill_fraction);
  const auto nx = static_cast<std::uint64_t>(std::floor(sb.length / lat));
  const auto ny = static_cast<std::uint64_t>(std::floor(sb.width / lat));
  const auto nz = static_cast<std::uint64_t>(std::ceil(static_cast<double>(out.particles) / static_cast<double>(std::max<std::uint64_t>(1, nx * ny))));
  if (src.bed == nullptr) out.particles = nx * ny * nz;
  const double dt = out.time_step_s;
  const auto n_mon = static_cast<std::uint64_t>(std::max(1.0, std::round(s.monitor_interval / dt)));
  out.drive_steps = static_cast<std::uint64_t>(std::ceil(((s.end_x - s.start_x) / s.speed + 0.5 * s.drive_ramp_time) / dt)) + 1;
  const auto lower_steps = static_cast<std::uint64_t>(std::ceil(s.max_lower_time / dt));

  // The box: the bin, the tire's whole travel (a mesh element may not leave it) and room above.
  const double grain = 2.0 * sb.radius * (1.0 + sb.radius_spread);
  const double x_lo = std::min(-grain, s.start_x - r - 0.05);
  const double x_hi = std::max(sb.length + grain, s.end_x + r + 0.05);
  const double y_half = 0.5 * sb.width + grain;
  const double column = sand_fill_column(sb);
  const double bed_top = src.bed != nullptr ? out.tire_start_z_m + r : std::max(column, sb.depth) + 2.0 * r;
  const double z_hi = bed_top + 0.1;

  // Files: the tire, the bed.
  write_ascii_stl((d / "tire.stl").string(), tire, "tire");
  out.files.push_back("tire.stl");
  const std::uint64_t ghost_id = out.particles + 1;
  if (src.bed != nullptr) {
    std::string o = fmt::format("LIGGGHTS data file: terra's settled bed ({} spheres; atom_style granular)\n\n{} atoms\n4 atom types\n\n",
                                bed.size(), bed.size());
    o += fmt::format("{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n\nAtoms\n\n", g17(x_lo), g17(x_hi), g17(-y_half), g17(y_half), 0.0, g17(z_hi));
    // ids 1..N in terra's id order (stable for the import)
    std::vector<std::size_t> order(bed.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t i = order[k];
      const double rho = bed.mass[i] / (4.0 / 3.0 * std::numbers::pi * bed.radius[i] * bed.radius[i] * bed.radius[i]);
      o += fmt::format("{} 1 {:.12g} {:.12g} {:.12g} {:.12g} {:.12g}\n", k + 1, 2.0 * bed.radius[i], rho, bed.position[i].x,
                       bed.position[i].y, bed.position[i].z);
    }
    o += "\nVelocities\n\n";
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t i = order[k];
      o += fmt::format("{} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g}\n", k + 1, bed.velocity[i].x, bed.velocity[i].y, bed.velocity[i].z,
                       bed.angular_velocity[i].x, bed.angular_velocity[i].y, bed.angular_velocity[i].z);
    }
    write_file(d / "bed.data", o);
    out.files.push_back("bed.data");
  }

  // The deck.
  const Types t = bin_types(sb);
  std::string o;
  o += fmt::format(
      "# terra soil bin (paper 5.1) for LIGGGHTS 3.8: {} spheres of R {} m (+-{} %), a {} x {} m steel bin,\n"
      "# the tire (tire.stl, outer radius {:.4f} m) under W = {} N at v = {} m/s, slip {} (omega = {:.6g} rad/s).\n"
      "# Written by `terra dem export --engine liggghts`; run with ./run.sh [RANKS]; read back with\n"
      "# `terra dem import --engine liggghts DIR`. Every number below comes from terra's BinSettings.\n"
      "# Stages (terra's run_bin): 2 lower at {} m/s until F_z >= W, then free in z under\n"
      "# m z'' = F_z - W - c z' (c = m / {} s) until at rest; 3 drive from x = {} to {} m, v and omega ramped\n"
      "# as 3 s^2 - 2 s^3 over {} s, free in z with c = m / {} s. -var probe N: stop after N steps (a check).\n",
      out.particles, sb.radius, 100.0 * sb.radius_spread, sb.length, sb.width, r, s.load, s.speed, s.slip, omega, s.lower_speed,
      s.lower_time_constant, s.start_x, s.end_x, s.drive_ramp_time, s.drive_time_constant);
  o += "variable probe index 0\n"
       "atom_style granular\n"
       "atom_modify map array\n"
       "boundary f f f\n"
       "newton off\n"
       "communicate single vel yes\n"
       "units si\n"
       "# the rubber's E (and the smoke scale's sand's) is below LIGGGHTS' SI floor of 5e6 Pa, the steel's\n"
       "# above its ceiling of 1e9 Pa: both checks off\n"
       "soft_particles yes\nhard_particles yes\n";
  if (src.bed != nullptr) {
    o += "# terra's settled bed (settle_bed): the same grains as terra's run; no contact history carried over\n"
         "read_data bed.data\n";
  } else {
    o += fmt::format("region box block {} {} {} {} 0 {} units box\ncreate_box 4 box\n", g17(x_lo), g17(x_hi), g17(-y_half), g17(y_half), g17(z_hi));
  }
  o += fmt::format("neighbor {} bin\nneigh_modify delay 0\n", g17(0.5 * sb.radius));
  o += material_block(t, "1 sand, 2 steel (bin), 3 rubber (tire), 4 the ghost sphere of the tire's vertical motion", sb.contact.torsion);
  o += fmt::format("timestep {}\n", g17(dt));
  if (src.bed == nullptr) {
    // A jittered simple cubic lattice at terra's fill fraction: LIGGGHTS' random insertion (fix
    // insert/pack) of 5.4 million spheres at that fraction had not finished after 25 min on 2 ranks.
    o += fmt::format(
        "# Stage 1a: {} spheres ({} x {} x {}) on a simple cubic lattice of spacing {:.6g} m (solid fraction {}, terra's\n"
        "# fill fraction; terra's count {} rounded up to whole layers), each moved at random by up to +-{:.3g} m\n"
        "# (the gaps are {:.3g} m); the settling follows once the walls and gravity are set. (LIGGGHTS' random\n"
        "# insertion, fix insert/pack, of 5.4 million spheres at this fraction had not finished after 25 min\n"
        "# on 2 ranks.)\n",
        out.particles, nx, ny, nz, lat, sand_fill_fraction, sand_bed_count(sb), 0.4 * (lat - 2.0 * sb.radius), lat - 2.0 * sb.radius);
    // lattice points at (i + 1/2) spacing from the bin's floor, end and side: every sphere inside it
    const double oy = -0.5 * sb.width / lat + 0.5 - std::floor(-0.5 * sb.width / lat + 0.5);
    o += fmt::format("lattice sc {} origin 0.5 {} 0.5\n", g17(lat), g17(oy));
    o += fmt::format("region fill block 0.0 {} {} {} 0.0 {} units box\n", g17(static_cast<double>(nx) * lat), g17(-0.5 * sb.width),
                     g17(-0.5 * sb.width + static_cast<double>(ny) * lat), g17(static_cast<double>(nz) * lat));
    o += "create_atoms 1 region fill\n";
    o += fmt::format("set type 1 diameter {} density {}\n", g17(2.0 * sb.radius), num(sb.density));
    o += fmt::format("displace_atoms all random {0} {0} {0} 49979687 units box\n", g17(0.4 * (lat - 2.0 * sb.radius)));
  }
  o += "group sand type 1\n";
  o += "# The bin: five steel planes (make_bin_engine)\n";
  const std::string wall = "wall/gran model hertz tangential history rolling_friction cdt primitive type 2";
  const char* tq = torsion_word(sb.contact.torsion);
  o += fmt::format("fix floor sand {} zplane 0.0 torsionTorque {}\n", wall, tq);
  o += fmt::format("fix end0 sand {} xplane 0.0 torsionTorque {}\n", wall, tq);
  o += fmt::format("fix end1 sand {} xplane {} torsionTorque {}\n", wall, g17(sb.length), tq);
  o += fmt::format("fix side0 sand {} yplane {} torsionTorque {}\n", wall, g17(-0.5 * sb.width), tq);
  o += fmt::format("fix side1 sand {} yplane {} torsionTorque {}\n", wall, g17(0.5 * sb.width), tq);
  o += fmt::format("fix grav sand gravity {} vector 0.0 0.0 -1.0\n", gravity);
  o += "fix integ all nve/sphere\n"
       "compute rke all erotate/sphere\n"
       "compute tke all ke\n"
       "compute rad all property/atom radius\nvariable top atom z+c_rad\n"
       "compute top sand reduce max v_top\n"
       "thermo_style custom step atoms c_tke c_rke c_top cpu\n"
       "thermo_modify lost ignore norm no\n";
  const double m_mean = sb.density * 4.0 / 3.0 * std::numbers::pi * std::pow(sb.radius, 3) * (1.0 + sb.radius_spread * sb.radius_spread);
  if (src.bed == nullptr) {
    const double ke_limit = sb.settle_energy_ratio * m_mean * gravity * sb.radius * static_cast<double>(out.particles);
    const auto check = static_cast<std::uint64_t>(std::max(1.0, std::round(2e-3 / dt)));
    o += fmt::format(
        "# Stage 1 (LIGGGHTS, not terra: terra does not settle {} spheres in reasonable time): {} spheres\n"
        "# placed at solid fraction {} (stage 1a; terra's fill column is 0 < z < {:.6g} m), settled until\n"
        "# the kinetic energy (translation + rotation) is below {} x N m g R = {:.6g} J, checked every {} steps\n"
        "# once t >= sqrt(2 H / g) (settle_bed's criterion); at most {} s.\n",
        out.particles, out.particles, sand_fill_fraction, column, sb.settle_energy_ratio, ke_limit, check, sb.max_settle_time);
    o += fmt::format("thermo {}\nrun 0\n", check);
    o += "if \"${probe} > 0\" then \"run ${probe}\" \"print 'terra: probe done' append stages.txt\" \"jump SELF finish\"\n";
    o += fmt::format("variable tnow equal step*{}\nvariable kin equal c_tke+c_rke\n", g17(dt));
    o += fmt::format("variable atrest equal \"(v_tnow>={})&&(v_kin<{})\"\n", g17(std::sqrt(2.0 * column / gravity)), g17(ke_limit));
    o += loop_guard("ns", static_cast<std::uint64_t>(std::ceil(sb.max_settle_time / (static_cast<double>(check) * dt))) + 1);
    o += fmt::format("label settle\nrun {} pre no post no\n", check);
    o += "if \"${atrest} == 1\" then \"jump SELF settled\"\n";
    o += "next ns\njump SELF settle\n";
    o += fmt::format("print \"failed the bed is not at rest by max settle time {} s\" append stages.txt\njump SELF finish\n", sb.max_settle_time);
    o += "label settled\nwrite_data settled.data\n";
    o += "# the tire's start: 2 mm above the highest sphere top plus r (terra's rule over the tire's footprint\n"
         "# is at most this high)\n";
    o += fmt::format("variable zstart equal c_top+{}+0.002\n", g17(r));
    o += "variable z0 equal ${zstart}\n";
  } else {
    o += fmt::format("# The tire's start (run_bin): 2 mm above the highest centre height at which it could touch a grain\n"
                     "variable z0 equal {}\n",
                     g17(out.tire_start_z_m));
    o += "thermo 1000\nrun 0\n";
  }
  o += fmt::format("variable x0 equal {}\n", g17(s.start_x));
  o += "print \"z_start ${z0}\" append stages.txt\n";
  o += "reset_timestep 0\n";
  o += fmt::format(
      "# The tire: a mesh wall of rubber; the sand's force and torque on it about the axle (the stress\n"
      "# module's reference point moves with the mesh). LIGGGHTS' mesh servo cannot be combined with\n"
      "# fix move/mesh, so the vertical motion is integrated by a ghost sphere (type 4, mass {} kg, no\n"
      "# contacts) whose vertical speed moves the mesh; the spin is superposed about the moving axle.\n",
      s.tire_mass);
  o += "# curvature 5: facets bending by less than 5 degrees are one smooth surface (the tread's columns are\n"
       "# ~1 degree apart; LIGGGHTS' default of 0.256 makes every facet edge a contact of its own, which\n"
       "# raised the torque by 38 % against terra's mesh contact: validation/dem/liggghts); curvature_tolerant:\n"
       "# the side discs' sliver facets have angles below 5 degrees\n";
  o += "fix tire all mesh/surface/stress file tire.stl type 3 move ${x0} 0.0 ${z0} curvature 5 curvature_tolerant yes "
       "reference_point ${x0} 0.0 ${z0}\n";
  o += fmt::format("fix tirewall sand wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 1 meshes tire torsionTorque {}\n",
                   torsion_word(sb.contact.torsion));
  const double ghost_r = sb.radius;
  o += fmt::format("create_atoms 4 single ${{x0}} 0.0 ${{z0}} units box\ngroup ghost type 4\n");
  o += fmt::format("set group ghost diameter {} density {}\n", g17(2.0 * ghost_r), g17(s.tire_mass / (4.0 / 3.0 * std::numbers::pi * std::pow(ghost_r, 3))));
  o += "neigh_modify exclude type 1 4\n";
  o += fmt::format("velocity ghost set 0.0 0.0 {} units box\n", g17(-s.lower_speed));
  o += fmt::format("variable gvz equal vz[{}]\n", ghost_id);
  o += "variable zero equal 0.0\nvariable vx equal 0.0\nvariable om equal 0.0\n";
  o += "fix mv1 all move/mesh mesh tire linear/variable v_vx v_zero v_gvz\n";
  o += "fix mv2 all move/mesh mesh tire rotate/variable origin ${x0} 0.0 ${z0} axis 0.0 1.0 0.0 omega v_om\n";
  o += "# Monitors every monitor interval (terra's BinSample): t, x, z of the axle, the sand's force on the\n"
       "# tire (x: drawbar pull, z: vertical), the drive torque -M_y, the stage, then the means over every\n"
       "# step of the interval of x, z, F_x, F_z and the torque.\n";
  o += fmt::format("variable t equal step*{}\n", g17(dt));
  o += "variable x equal f_tire[7]\nvariable z equal f_tire[9]\nvariable fx equal f_tire[1]\nvariable fz equal f_tire[3]\n"
       "variable tq equal -f_tire[5]\nvariable stage equal 2\n";
  o += fmt::format("fix avg all ave/time 1 {} {} v_x v_z v_fx v_fz v_tq v_gvz\n", n_mon, n_mon);
  o += "variable mx equal f_avg[1]\nvariable mz equal f_avg[2]\nvariable mfx equal f_avg[3]\nvariable mfz equal f_avg[4]\n"
       "variable mtq equal f_avg[5]\nvariable mvz equal f_avg[6]\n";
  o += fmt::format("fix mon all print {} \"${{t}} ${{x}} ${{z}} ${{fx}} ${{fz}} ${{tq}} ${{stage}} ${{mx}} ${{mz}} ${{mfx}} ${{mfz}} ${{mtq}}\" "
                   "screen no file monitor.txt title \"# t_s x_m z_m drawbar_pull_N vertical_force_N torque_Nm stage mean_x_m mean_z_m "
                   "mean_drawbar_pull_N mean_vertical_force_N mean_torque_Nm\"\n",
                   n_mon);
  o += fmt::format("thermo {}\nthermo_style custom step atoms v_t v_x v_z v_fx v_fz v_tq cpu\nthermo_modify lost ignore norm no\n", n_mon);
  o += fmt::format("# the ghost's force: off (the lowering at constant speed) until the sand first carries W\n"
                   "variable latch equal \"(v_fz>={})||(abs(v_gvz+{})>1e-9)\"\n"
                   "variable gforce equal v_latch*(v_fz-{}-{}*v_gvz)\nfix gf ghost addforce 0.0 0.0 v_gforce\n",
                   g17(s.load), g17(s.lower_speed), g17(s.load), g17(s.tire_mass / s.lower_time_constant));
  o += "run 0\n";
  o += "if \"${probe} > 0\" then \"run ${probe}\" \"print 'terra: probe done' append stages.txt\" \"jump SELF finish\"\n";
  o += fmt::format(
      "# Stage 2: down at {} m/s; from the first step at which the sand carries W = {} N the tire is free in z,\n"
      "# m z'' = F_z - W - c z', c = {} N s/m (the ghost's force is latched on by that step: from then on its\n"
      "# speed differs from the lowering speed), until over a monitor interval |mean F_z - W| < 5 % W and\n"
      "# |mean z'| < {} m/s, at least 0.05 s after the release (checked at the monitor steps: the release time\n"
      "# is the first such step after it, up to one interval late). approach.txt has every step of the stage:\n"
      "# its first row with F_z > 0 is the touch height z_touch (paper 5.3), its first with F_z >= W the release.\n",
      s.lower_speed, s.load, s.tire_mass / s.lower_time_constant, s.rest_velocity);
  o += "fix appr all print 1 \"${t} ${z} ${fz}\" screen no file approach.txt title \"# t_s z_m vertical_force_N\"\n";
  o += "run 0 post no\n";
  o += "variable released equal 0\nvariable tfree equal 0.0\n";
  o += fmt::format("variable rested equal \"(v_released==1)&&(v_t-v_tfree>=0.05)&&(abs(v_mvz)<{})&&(abs(v_mfz-{})<{})\"\n",
                   g17(s.rest_velocity), g17(s.load), g17(0.05 * s.load));
  o += fmt::format("variable nleft equal {}-step%{}\n", n_mon, n_mon);
  o += loop_guard("nc", lower_steps / n_mon + 2);
  o += "label lower\nrun ${nleft} pre no post no\n"
       "if \"${released} == 0 && ${latch} == 1\" then \"variable released equal 1\" \"variable tfree equal ${t}\"\n"
       "if \"${rested} == 1\" then \"jump SELF rested\"\n";
  o += fmt::format("if \"${{t}} > {}\" then \"print 'failed the tire is not at rest under {} N by max lower time {} s' append stages.txt\" "
                   "\"jump SELF finish\"\n",
                   g17(s.max_lower_time), s.load, s.max_lower_time);
  o += "next nc\njump SELF lower\nlabel rested\nunfix appr\n";
  o += fmt::format("# Stage 3: the drive, {} steps to x = {} m; v and omega = {:.9g} rad/s ramped over {} s (at each step's midpoint)\n",
                   out.drive_steps, s.end_x, omega, s.drive_ramp_time);
  o += "print \"t_drive ${t}\" append stages.txt\nprint \"z_lowered ${z}\" append stages.txt\n";
  o += "variable td equal ${t}\nvariable stage equal 3\n";
  const double cd = s.drive_time_constant > 0.0 ? s.tire_mass / s.drive_time_constant : 0.0;
  o += fmt::format("variable gforce equal v_fz-{}-{}*v_gvz\n", g17(s.load), g17(cd));
  if (s.drive_ramp_time > 0.0)
    // (LIGGGHTS' formulas have no two-argument min/max: the clamp to [0, 1] by comparisons)
    o += fmt::format("variable ru equal \"((step+0.5)*{}-v_td)/{}\"\nvariable rs equal \"(v_ru>=1.0)+(v_ru>0.0)*(v_ru<1.0)*v_ru\"\n"
                     "variable ramp equal \"v_rs*v_rs*(3.0-2.0*v_rs)\"\n",
                     g17(dt), g17(s.drive_ramp_time));
  else
    o += "variable ramp equal 1.0\n";
  o += fmt::format("variable vx equal {}*v_ramp\nvariable om equal {}*v_ramp\n", g17(s.speed), g17(omega));
  o += fmt::format("run {}\n", out.drive_steps);
  o += "print \"t_end ${t}\" append stages.txt\nprint \"done 1\" append stages.txt\n";
  o += "label finish\n";
  // The deck, how to run it (and below, what to read back).
  write_deck(d, "bin", o, 64, "24:00:00", out);
  auto meta = src.meta;
  meta["experiment"] = "bin";
  meta["engine"] = "liggghts";
  meta["particles"] = num(static_cast<double>(out.particles));
  meta["time_step_s"] = g17(dt);
  meta["outer_radius_m"] = g17(r);
  meta["bed"] = src.bed != nullptr ? "bed.data" : "settled.data";
  meta["bed_settled_by"] = src.bed != nullptr ? "terra" : "liggghts";
  if (src.bed != nullptr) meta["surface_z_m"] = g17(surface);
  meta["monitor_steps"] = num(static_cast<double>(n_mon));
  write_file(d / "terra.meta", meta_file_text(meta));
  out.files.push_back("terra.meta");
  return out;
}

auto export_liggghts_repose(const ReposeSettings& s, std::uint64_t seed, const std::string& dir, std::map<std::string, std::string> meta)
    -> LiggghtsExport {
  validate(s);
  check_liggghts_law(s.contact);
  if (s.fill_from_settled) raise_field("fill from settled", "true", "is not exported (the count would come from a first LIGGGHTS run)");
  if (s.fill_static_friction >= 0.0 || s.fill_rolling_friction >= 0.0)
    raise_field("fill friction", num(std::max(s.fill_static_friction, s.fill_rolling_friction)),
                "is not exported (the deck prepares the column with the sand's own friction)");
  make_dir(dir);
  const fs::path d(dir);
  LiggghtsExport out;
  const std::size_t count = repose_particle_count(s);
  const std::vector<FillSphere> fill = repose_fill(s, seed, count);
  const double column = repose_fill_column(s, count);
  const double rc = 0.5 * s.cylinder_diameter;
  const double rmax = s.radius * (1.0 + s.radius_spread);
  const double tube_length = std::max(s.cylinder_height, column + rmax);
  out.particles = fill.size();
  out.time_step_s = s.rayleigh_fraction * rayleigh_time(s.radius * (1.0 - s.radius_spread), s.density, s.youngs_modulus, s.poisson);
  const double dt = out.time_step_s;
  // The heap's room: the column falls into a heap of foot radius at most ~ its volume over a monolayer.
  const double spread = std::max(16.0 * rc, 4.0 * std::sqrt(static_cast<double>(count)) * rmax);
  const double lift_top = 2.0 * tube_length + 0.05;

  // The cylinder as a mesh (LIGGGHTS lifts a mesh, not a primitive): 128 facets around, wound inward.
  TriangleMesh tube;
  constexpr int around = 128;
  const int rings = std::max(2, static_cast<int>(std::ceil(tube_length / (2.0 * std::numbers::pi * rc / around))) + 1);
  for (int k = 0; k < rings; ++k)
    for (int j = 0; j < around; ++j) {
      const double a = 2.0 * std::numbers::pi * j / around;
      tube.vertices.push_back({rc * std::cos(a), rc * std::sin(a), tube_length * k / (rings - 1)});
    }
  for (int k = 0; k + 1 < rings; ++k)
    for (int j = 0; j < around; ++j) {
      const auto a = static_cast<std::uint32_t>(k * around + j), b = static_cast<std::uint32_t>(k * around + (j + 1) % around);
      const auto c = a + around, e = b + around;
      tube.triangles.push_back({a, c, b});
      tube.triangles.push_back({b, c, e});
    }
  write_ascii_stl((d / "cylinder.stl").string(), tube, "cylinder");
  out.files.push_back("cylinder.stl");

  std::string data = fmt::format("LIGGGHTS data file: terra's repose fill (seed {}, {} spheres; atom_style granular)\n\n{} atoms\n3 atom types\n\n",
                                 seed, fill.size(), fill.size());
  data += fmt::format("{} {} xlo xhi\n{} {} ylo yhi\n0 {} zlo zhi\n\nAtoms\n\n", g17(-spread), g17(spread), g17(-spread), g17(spread),
                      g17(tube_length + lift_top));
  for (std::size_t k = 0; k < fill.size(); ++k)
    data += fmt::format("{} 1 {:.12g} {} {:.12g} {:.12g} {:.12g}\n", k + 1, 2.0 * fill[k].radius, num(s.density), fill[k].x.x, fill[k].x.y, fill[k].x.z);
  write_file(d / "fill.data", data);
  out.files.push_back("fill.data");

  const double m_mean = s.density * 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius, 3) * (1.0 + s.radius_spread * s.radius_spread);
  const double ke_limit = s.settle_energy_ratio * m_mean * gravity * s.radius * static_cast<double>(count);
  const auto check = static_cast<std::uint64_t>(std::max(1.0, std::round(1e-3 / dt)));
  const std::uint64_t max_checks = static_cast<std::uint64_t>(std::ceil(s.max_time / (static_cast<double>(check) * dt))) + 1;
  std::string o;
  o += fmt::format(
      "# terra angle of repose, cylinder method (paper 3.3.1), for LIGGGHTS 3.8: {} spheres of R {} m from\n"
      "# terra's fill (seed {}) in a steel cylinder of {} m inner diameter (cylinder.stl, 128 facets: terra's is\n"
      "# exact), settled, the cylinder lifted at {} m/s until its rim is above every sphere, the heap rested\n"
      "# (kinetic energy < {} x N m g R, checked every {} steps), written to heap.dump. Read back with\n"
      "# `terra dem import --engine liggghts DIR`. -var probe N: stop after N steps (a check).\n",
      count, s.radius, seed, s.cylinder_diameter, s.lift_speed, s.settle_energy_ratio, check);
  o += "variable probe index 0\natom_style granular\natom_modify map array\nboundary f f f\nnewton off\n"
       "communicate single vel yes\nunits si\n# E outside LIGGGHTS' SI range 5e6..1e9 Pa (the steel, the coarse sand): checks off\n"
       "soft_particles yes\nhard_particles yes\nread_data fill.data\n";
  o += fmt::format("neighbor {} bin\nneigh_modify delay 0\n", g17(0.2 * s.radius));
  const PairProperties fp = repose_floor_pair(s);
  o += fmt::format("# Materials (atom types): 1 sand, 2 steel (the cylinder), 3 the floor (steel; its contact with the\n"
                   "# sand: {})\n",
                   s.floor_contact == ReposeSettings::Floor::sand ? "the sand's own, a base covered with the same sand" : "the floor's own");
  o += fmt::format("fix m1 all property/global youngsModulus peratomtype {} {} {}\n", num(s.youngs_modulus), num(s.wall_youngs_modulus),
                   num(s.wall_youngs_modulus));
  o += fmt::format("fix m2 all property/global poissonsRatio peratomtype {} {} {}\n", num(s.poisson), num(s.wall_poisson), num(s.wall_poisson));
  // the 3 x 3 pair matrix, row by row: sand-sand, sand-steel, sand-floor; steel-steel and steel-floor are never in contact
  auto pm = [](double ss, double sw, double sf) {
    return fmt::format(" {0} {1} {2} {1} {1} {1} {2} {1} {1}", num(ss), num(sw), num(sf));
  };
  o += "fix m3 all property/global coefficientRestitution peratomtypepair 3" + pm(s.restitution, s.wall_restitution, fp.restitution) + "\n";
  o += "fix m4 all property/global coefficientFriction peratomtypepair 3" + pm(s.static_friction, s.wall_static_friction, fp.friction) + "\n";
  o += "fix m5 all property/global coefficientRollingFriction peratomtypepair 3" +
       pm(s.rolling_friction, s.wall_rolling_friction, fp.rolling_friction) + "\n";
  const char* tq = torsion_word(s.contact.torsion);
  o += rolling_note(s.contact.torsion);
  o += fmt::format("pair_style gran model hertz tangential history rolling_friction cdt torsionTorque {}\npair_coeff * *\n", tq);
  o += fmt::format("timestep {}\n", g17(dt));
  o += fmt::format("fix floor all wall/gran model hertz tangential history rolling_friction cdt primitive type 3 zplane 0.0 torsionTorque {}\n", tq);
  o += "fix cyl all mesh/surface file cylinder.stl type 2\n";
  o += fmt::format("fix cylwall all wall/gran model hertz tangential history rolling_friction cdt mesh n_meshes 1 meshes cyl torsionTorque {}\n", tq);
  o += fmt::format("fix grav all gravity {} vector 0.0 0.0 -1.0\nfix integ all nve/sphere\n", gravity);
  o += "compute rke all erotate/sphere\ncompute tke all ke\ncompute rad all property/atom radius\nvariable top atom z+c_rad\ncompute top all reduce max v_top\n";
  o += fmt::format("variable tnow equal step*{}\nvariable kin equal c_tke+c_rke\n", g17(dt));
  o += fmt::format("thermo {}\nthermo_style custom step atoms c_tke c_rke c_top cpu\nthermo_modify lost ignore norm no\n", check);
  o += "run 0\nif \"${probe} > 0\" then \"run ${probe}\" \"print 'terra: probe done' append stages.txt\" \"jump SELF finish\"\n";
  const double t_fall = std::sqrt(2.0 * column / gravity);
  const double t_rest = std::sqrt(2.0 * s.fill_height / gravity);
  // The lift starts as in repose.cpp: by its own energy criterion, or at a stated time.
  const double ke_lift = s.lift_energy_ratio * m_mean * gravity * s.radius * static_cast<double>(count);
  if (s.lift_time >= 0.0) {
    o += fmt::format("# Settle until t = {:.6g} s (the lift starts then, whatever the column's state)\n", s.lift_time);
    o += fmt::format("variable settled equal \"v_tnow>={}\"\n", g17(s.lift_time));
    if (s.lift_time == 0.0) o += "jump SELF settled\n";
  } else {
    o += fmt::format("# Settle: once t >= sqrt(2 H / g) = {:.6g} s and the kinetic energy < {:.6g} J\n", t_fall, ke_lift);
    o += fmt::format("variable settled equal \"(v_tnow>={})&&(v_kin<{})\"\n", g17(t_fall), g17(ke_lift));
  }
  o += loop_guard("ns", max_checks);
  o += fmt::format("label settle\nrun {} pre no post no\nif \"${{settled}} == 1\" then \"jump SELF settled\"\nnext ns\njump SELF settle\n", check);
  o += fmt::format("print \"failed not at rest by max time {} s (settle)\" append stages.txt\njump SELF finish\n", s.max_time);
  o += "label settled\nprint \"t_settled ${tnow}\" append stages.txt\n";
  o += fmt::format("# Lift at {} m/s until the rim is above every sphere's top\n", s.lift_speed);
  o += fmt::format("variable tl0 equal ${{tnow}}\nfix lift all move/mesh mesh cyl linear 0.0 0.0 {}\n"
                   "run 0 post no\n", g17(s.lift_speed));
  o += fmt::format("variable clear equal \"{}*(v_tnow-v_tl0)>c_top\"\n", g17(s.lift_speed));
  o += loop_guard("nl", max_checks);
  o += fmt::format("label lift\nrun {} pre no post no\nif \"${{clear}} == 1\" then \"jump SELF lifted\"\nnext nl\njump SELF lift\n", check);
  o += fmt::format("print \"failed not at rest by max time {} s (lift)\" append stages.txt\njump SELF finish\n", s.max_time);
  o += "label lifted\nunfix lift\nrun 0 post no\nprint \"t_lifted ${tnow}\" append stages.txt\nvariable tr0 equal ${tnow}\n";
  o += fmt::format("# Rest: at least sqrt(2 h / g) = {:.6g} s after the lift, then the energy criterion\n", t_rest);
  o += fmt::format("variable rested equal \"(v_tnow-v_tr0>={})&&(v_kin<{})\"\n", g17(t_rest), g17(ke_limit));
  o += loop_guard("nr", max_checks);
  o += fmt::format("label rest\nrun {} pre no post no\nif \"${{rested}} == 1\" then \"jump SELF rested\"\nnext nr\njump SELF rest\n", check);
  o += fmt::format("print \"failed not at rest by max time {} s (rest)\" append stages.txt\njump SELF finish\n", s.max_time);
  o += "label rested\nprint \"t_end ${tnow}\" append stages.txt\n"
       "dump heap all custom 1 heap.dump id x y z radius\nrun 0\nundump heap\nprint \"done 1\" append stages.txt\nlabel finish\n";
  write_deck(d, "repose", o, 16, "02:00:00", out);
  meta["experiment"] = "repose";
  meta["engine"] = "liggghts";
  meta["particles"] = num(static_cast<double>(count));
  meta["time_step_s"] = g17(dt);
  meta["seed"] = num(static_cast<double>(seed));
  write_file(d / "terra.meta", meta_file_text(meta));
  out.files.push_back("terra.meta");
  return out;
}

// --- read back ----------------------------------------------------------------------------------

namespace {

// Parse a finite double from the whole token.
auto parse_number(const std::string& tok, double& v) -> bool {
  if (tok.empty() || tok.size() > 64) return false;
  std::size_t used = 0;
  try {
    v = std::stod(tok, &used);
  } catch (...) {
    return false;
  }
  return used == tok.size() && std::isfinite(v);
}

auto shown(const std::string& line) -> std::string { return line.size() > 80 ? line.substr(0, 77) + "..." : line; }

auto open_in(const std::string& path, std::ifstream& in) -> void {
  in.open(path);
  if (!in) raise_field("file", path, "cannot be read (missing or unreadable)");
}

// f(line, first, n) for every line of `in` that holds data: n counts from 1, '\r' is dropped, and
// blank lines and comments (first non-blank character '#') are passed over.
template <class F>
void for_each_data_line(std::istream& in, F&& f) {
  std::string text;
  std::size_t n = 0;
  while (std::getline(in, text)) {
    ++n;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string::npos || text[first] == '#') continue;
    f(static_cast<const std::string&>(text), static_cast<std::size_t>(first), n);
  }
}

}  // namespace

auto read_liggghts_monitor(std::istream& in, const std::string& name) -> std::vector<LiggghtsMonitorRow> {
  std::vector<LiggghtsMonitorRow> rows;
  for_each_data_line(in, [&](const std::string& line, [[maybe_unused]] std::size_t first, std::size_t n) {
    std::istringstream ls(line);
    std::vector<double> v;
    std::string tok;
    while (ls >> tok) {
      double x = 0.0;
      if (!parse_number(tok, x))
        raise_field(fmt::format("row {}", n), shown(line), fmt::format("'{}' is not a finite number", shown(tok)), name);
      v.push_back(x);
      if (v.size() > 12) break;
    }
    if (v.size() != 12) raise_field(fmt::format("row {}", n), shown(line), "must hold 12 numbers (t x z fx fz torque stage and 5 means)", name);
    if (!(v[6] == 2.0 || v[6] == 3.0)) raise_field(fmt::format("row {}", n), shown(line), "its stage (column 7) must be 2 or 3", name);
    LiggghtsMonitorRow r{v[0], v[1], v[2], v[3], v[4], v[5], static_cast<int>(v[6]), v[7], v[8], v[9], v[10], v[11]};
    if (!rows.empty() && !(r.t > rows.back().t))
      raise_field(fmt::format("row {}", n), shown(line), fmt::format("its time must exceed the previous row's {}", rows.back().t), name);
    if (!rows.empty() && r.stage < rows.back().stage)
      raise_field(fmt::format("row {}", n), shown(line), "its stage must not go back from 3 to 2", name);
    rows.push_back(r);
  });
  if (rows.empty()) raise_field("rows", "0", "a monitor file must hold at least one row", name);
  return rows;
}

auto read_liggghts_monitor(const std::string& path) -> std::vector<LiggghtsMonitorRow> {
  std::ifstream in;
  open_in(path, in);
  return read_liggghts_monitor(in, path);
}

auto read_liggghts_approach(std::istream& in, const std::string& name, double load) -> LiggghtsApproach {
  LiggghtsApproach a;
  double t_last = -std::numeric_limits<double>::infinity();
  for_each_data_line(in, [&](const std::string& line, [[maybe_unused]] std::size_t first, std::size_t n) {
    std::istringstream ls(line);
    double v[3];
    std::string tok;
    int k = 0;
    while (k < 3 && ls >> tok) {
      if (!parse_number(tok, v[k])) raise_field(fmt::format("row {}", n), shown(line), fmt::format("'{}' is not a finite number", shown(tok)), name);
      ++k;
    }
    if (k != 3 || (ls >> tok)) raise_field(fmt::format("row {}", n), shown(line), "must hold 3 numbers (t z F_z)", name);
    if (!(v[0] > t_last)) raise_field(fmt::format("row {}", n), shown(line), fmt::format("its time must exceed the previous row's {}", t_last), name);
    t_last = v[0];
    ++a.rows;
    if (!a.touched && v[2] > 0.0) {
      a.touched = true;
      a.touch_z = v[1];
    }
    if (!a.released && v[2] >= load) {
      a.released = true;
      a.t_free = v[0];
    }
  });
  if (!a.touched) raise_field("vertical force", "never > 0", "the approach must reach the sand (is the run finished?)", name);
  return a;
}

auto read_liggghts_approach(const std::string& path, double load) -> LiggghtsApproach {
  std::ifstream in;
  open_in(path, in);
  return read_liggghts_approach(in, path, load);
}

auto read_key_values(std::istream& in, const std::string& name) -> std::map<std::string, std::string> {
  std::map<std::string, std::string> kv;
  for_each_data_line(in, [&](const std::string& line, [[maybe_unused]] std::size_t first, std::size_t n) {
    const auto sp = line.find(' ', first);
    if (sp == std::string::npos) raise_field(fmt::format("line {}", n), shown(line), "must be 'key value'", name);
    const auto vstart = line.find_first_not_of(' ', sp);
    kv[line.substr(first, sp - first)] = vstart == std::string::npos ? "" : line.substr(vstart);
  });
  return kv;
}

auto read_key_values(const std::string& path) -> std::map<std::string, std::string> {
  std::ifstream in;
  open_in(path, in);
  return read_key_values(in, path);
}

auto summarize_liggghts_bin(const BinSettings& s, const std::vector<LiggghtsMonitorRow>& rows, const LiggghtsStages& st,
                            double surface_z, double outer_radius, const std::string& name) -> BinResult {
  BinResult res;
  res.surface_z_m = surface_z;
  res.reference_z_m = surface_z + outer_radius;
  res.touch_z_m = st.touch_z;
  res.t_drive_s = st.t_drive;
  res.omega_rad_s = s.speed / ((1.0 - s.slip) * outer_radius);
  res.lowered_sinkage_m = res.reference_z_m - st.z_lowered;
  res.lowered_sinkage_touch_m = res.touch_z_m - st.z_lowered;
  double x_drive = -1.0;
  for (const LiggghtsMonitorRow& r : rows) {
    if (r.stage == 3 && x_drive < 0.0) x_drive = r.x;
    res.series.push_back({r.t, r.x, r.z, r.force_x, r.force_z, r.torque, res.reference_z_m - r.z, r.stage});
  }
  if (x_drive < 0.0) raise_field("stage", "no row of stage 3", "the run must reach the drive (is it finished?)", name);
  // the drive starts at start_x (the tire does not move in x while lowered)
  x_drive = s.start_x;
  const double x_steady = steady_start_x(s, x_drive);
  std::vector<double> bx, bdp, bz, sx, sz, st_, ss;
  double sum_fx = 0.0, sum_fz = 0.0, sum_t = 0.0, sum_z = 0.0;
  for (const LiggghtsMonitorRow& r : rows) {
    if (r.stage != 3 || r.mean_x < x_steady) continue;
    if (bx.empty()) res.t_steady_s = r.t - s.monitor_interval;
    bx.push_back(r.mean_x);
    bdp.push_back(r.mean_force_x);
    bz.push_back(res.reference_z_m - r.mean_z);
    sum_fx += r.mean_force_x;
    sum_fz += r.mean_force_z;
    sum_t += r.mean_torque;
    sum_z += res.reference_z_m - r.mean_z;
    sx.push_back(r.force_x);
    sz.push_back(r.force_z);
    st_.push_back(r.torque);
    ss.push_back(res.reference_z_m - r.z);
  }
  if (bx.empty()) raise_field("steady from", num(s.steady_from), "leaves no monitor interval of the drive in the steady phase", name);
  const double n = static_cast<double>(bx.size());
  res.drawbar_pull_N = sum_fx / n;
  res.vertical_force_N = sum_fz / n;
  res.torque_Nm = sum_t / n;
  res.sinkage_m = sum_z / n;
  auto sd = [](const std::vector<double>& v) {
    if (v.size() < 2) return 0.0;
    double m = 0.0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    double q = 0.0;
    for (double x : v) q += (x - m) * (x - m);
    return std::sqrt(q / static_cast<double>(v.size() - 1));
  };
  res.drawbar_pull_sd_N = sd(sx);
  res.vertical_force_sd_N = sd(sz);
  res.torque_sd_Nm = sd(st_);
  res.sinkage_sd_m = sd(ss);
  res.steady_samples = sx.size();
  res.sinkage_touch_m = res.sinkage_m - (res.reference_z_m - res.touch_z_m);
  res.pull_drift = drift_test(bx, bdp);
  res.sinkage_drift = drift_test(bx, bz);
  res.steady = steady_verdict(res.pull_drift, res.sinkage_drift);
  res.t_end_s = rows.back().t;
  res.wall_seconds = st.wall_seconds;
  return res;
}

namespace {

auto number_of(const std::map<std::string, std::string>& kv, const std::string& key, const std::string& name) -> double {
  const auto it = kv.find(key);
  if (it == kv.end()) raise_field(key, "missing", "must be given", name);
  double v = 0.0;
  if (!parse_number(it->second, v)) raise_field(key, shown(it->second), "must be a finite number", name);
  return v;
}

auto stages_of(const std::string& path) -> LiggghtsStages {
  const auto kv = read_key_values(path);
  if (const auto f = kv.find("failed"); f != kv.end()) raise_field("failed", f->second, "the run failed", path);
  if (!kv.contains("done")) raise_field("done", "missing", "the run has not finished (no 'done' line)", path);
  LiggghtsStages st;
  st.t_drive = number_of(kv, "t_drive", path);
  st.z_lowered = number_of(kv, "z_lowered", path);
  if (kv.contains("wall_seconds")) st.wall_seconds = number_of(kv, "wall_seconds", path);
  if (kv.contains("ranks")) st.ranks = static_cast<int>(number_of(kv, "ranks", path));
  return st;
}

}  // namespace

auto import_liggghts_bin(const BinSettings& s, const std::string& dir, const std::map<std::string, std::string>& meta)
    -> LiggghtsBinImport {
  const fs::path d(dir);
  const std::string meta_path = (d / "terra.meta").string();
  const double r = number_of(meta, "outer_radius_m", meta_path);
  if (!(r > 0.0)) raise_field("outer_radius_m", num(r), "must be > 0", meta_path);
  LiggghtsStages st = stages_of((d / "stages.txt").string());
  st.touch_z = read_liggghts_approach((d / "approach.txt").string(), s.load).touch_z;
  const auto bed_it = meta.find("bed");
  if (bed_it == meta.end() || bed_it->second.empty() || bed_it->second.find('/') != std::string::npos)
    raise_field("bed", bed_it == meta.end() ? "missing" : bed_it->second, "must name the bed file in the run's directory", meta_path);
  const std::string bed_path = (d / bed_it->second).string();
  if (!fs::exists(bed_path)) raise_field("file", bed_path, "cannot be read (missing): the bed the surface is measured on");
  const BedData bed = read_lammps_data(bed_path);
  ParticleStore p;
  for (const BedAtom& a : bed.atoms)
    if (a.type == 1) p.add(a.x, 0.5 * a.diameter, a.density, sand_material);
  if (p.size() == 0) raise_field("atoms", "0 of type 1", "the bed must hold the sand", bed_path);
  const double surface = sand_surface_height(p, s.sand);
  const std::string mon = (d / "monitor.txt").string();
  LiggghtsBinImport out;
  out.meta = meta;
  out.result = summarize_liggghts_bin(s, read_liggghts_monitor(mon), st, surface, r, mon);
  out.result.particles = p.size();
  out.result.time_step_s = number_of(meta, "time_step_s", meta_path);
  const double steps = out.result.t_end_s / out.result.time_step_s;
  out.result.steps = static_cast<std::uint64_t>(std::llround(steps));
  out.result.wall_seconds = st.wall_seconds;
  return out;
}

auto import_liggghts_repose(const ReposeSettings& s, const std::string& dir) -> ReposeResult {
  const fs::path d(dir);
  const std::string stages = (d / "stages.txt").string();
  const auto kv = read_key_values(stages);
  if (const auto f = kv.find("failed"); f != kv.end()) raise_field("failed", f->second, "the run failed", stages);
  if (!kv.contains("done")) raise_field("done", "missing", "the run has not finished (no 'done' line)", stages);
  const std::string path = (d / "heap.dump").string();
  std::ifstream in;
  open_in(path, in);
  bool atoms = false;
  ReposeResult res;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r' || line.back() == '\t')) line.pop_back();
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      if (line != "ITEM: ATOMS id x y z radius") raise_field(fmt::format("line {}", n), shown(line), "must be 'ITEM: ATOMS id x y z radius'", path);
      atoms = true;
      continue;
    }
    if (!atoms) continue;
    std::istringstream ls(line);
    double v[5];
    std::string tok;
    int k = 0;
    while (k < 5 && ls >> tok) {
      if (!parse_number(tok, v[k])) raise_field(fmt::format("line {}", n), shown(line), "must be 5 finite numbers (id x y z radius)", path);
      ++k;
    }
    if (k != 5 || (ls >> tok) || !(v[4] > 0.0)) raise_field(fmt::format("line {}", n), shown(line), "must be 5 finite numbers (id x y z radius > 0)", path);
    res.positions.insert(res.positions.end(), {v[1], v[2], v[3]});
    res.radii.push_back(v[4]);
  }
  if (res.radii.empty()) raise_field("atoms", "0", "the heap dump must hold spheres", path);
  const SilhouetteAngle a = silhouette_angle(res.positions, res.radii, 2.0 * s.radius, s.fit_inner, s.fit_outer);
  res.silhouette_angle_deg = a.mean_deg;
  res.silhouette_angle_sd_deg = a.sd_deg;
  res.particles = res.radii.size();
  if (kv.contains("wall_seconds")) res.wall_seconds = number_of(kv, "wall_seconds", stages);
  return res;
}

}  // namespace terra::dem

namespace terra::dem {

auto meta_number(const std::map<std::string, std::string>& m, const std::string& key, const std::string& file) -> double {
  const auto it = m.find(key);
  if (it == m.end()) raise_field(key, "missing", "must be given", file);
  if (it->second == "none") return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  if (!parse_number(it->second, v)) raise_field(key, it->second, "must be a finite number or none", file);
  return v;
}

auto meta_text(const std::map<std::string, std::string>& m, const std::string& key, const std::string& file) -> std::string {
  const auto it = m.find(key);
  if (it == m.end()) raise_field(key, "missing", "must be given", file);
  return it->second;
}

auto import_liggghts_sweep(const std::vector<std::string>& dirs, const std::string& csv_path) -> LiggghtsSweepImport {
  LiggghtsSweepImport out;
  std::vector<std::map<std::string, std::string>> metas;
  for (const std::string& d : dirs) {
    if (!fs::is_directory(d)) raise_field("DIR", d, "must be a directory (an exported and run deck)");
    metas.push_back(read_key_values((fs::path(d) / "terra.meta").string()));
  }
  std::vector<double> slips;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const std::string mp = (fs::path(dirs[k]) / "terra.meta").string();
    const auto& m = metas[k];
    if (meta_text(m, "experiment", mp) != "bin") raise_field("experiment", meta_text(m, "experiment", mp), "must be bin (as the first DIR's)", mp);
    LiggghtsRunMeta run = bin_run_meta(m, mp);
    BinSettings& s = run.settings;
    s.slip = meta_number(m, "slip", mp);
    const double seed = meta_number(m, "seed", mp);
    if (!(seed >= 0.0 && seed <= 4e9 && seed == std::floor(seed))) raise_field("seed", fmt::format("{}", seed), "must be an integer in [0, 4e9]", mp);
    validate(s);
    if (k == 0) {
      out.tire = run.tire;
      out.scale = run.scale;
      out.base = s;
    } else if (run.tire != out.tire || run.scale != out.scale) {
      raise_field("tire / scale", fmt::format("{} / {}", run.tire, run.scale), fmt::format("must be the first DIR's {} / {}", out.tire, out.scale), mp);
    }
    const LiggghtsBinImport im = import_liggghts_bin(s, dirs[k], m);
    out.particles = im.result.particles;
    out.jobs.push_back({s.slip, static_cast<std::uint64_t>(seed)});
    out.results.push_back(im.result);
    out.rows.push_back(point_row(s.slip, static_cast<std::uint64_t>(seed), im.result));
    if (std::none_of(slips.begin(), slips.end(), [&](double x) { return same_slip(x, s.slip); })) slips.push_back(s.slip);
  }
  if (out.jobs.empty()) raise_field("DIR", "none", "name at least one exported run's directory");
  std::sort(slips.begin(), slips.end());
  std::uint64_t lo = out.jobs[0].seed;
  std::uint64_t hi = lo;
  for (const SweepJob& j : out.jobs) lo = std::min(lo, j.seed), hi = std::max(hi, j.seed);
  out.points = aggregate_points(out.rows, slips, lo, static_cast<int>(hi - lo + 1));
  runtime::write_durably(csv_path, sweep_csv_text(out.points));
  // the point rows as terra dem sweep stores them (points.csv's columns)
  std::string pts;
  for (std::size_t c = 0; c < point_columns().size(); ++c) pts += (c ? "," : "") + point_columns()[c];
  pts += "\n";
  for (const auto& row : out.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) pts += fmt::format("{}{:.10g}", c ? "," : "", row[c]);
    pts += "\n";
  }
  const fs::path parent = fs::path(csv_path).parent_path();
  runtime::write_durably((parent.empty() ? fs::path("points.csv") : parent / "points.csv").string(), pts);
  return out;
}

auto export_report(const LiggghtsExport& x, const std::string& experiment, const std::string& dir, const std::string& tire,
                   const std::string& scale, double slip, bool bed_by_terra, bool json) -> std::string {
  const bool bin = experiment == "bin";
  if (json) {
    json::Value j;
    j["engine"] = "liggghts";
    j["experiment"] = experiment;
    j["out"] = dir;
    if (bin) {
      j["tire"] = tire;
      j["scale"] = scale;
      j["slip"] = slip;
    }
    j["particles"] = x.particles;
    j["time_step_s"] = x.time_step_s;
    if (bin) {
      j["drive_steps"] = x.drive_steps;
      j["bed_settled_by"] = bed_by_terra ? "terra" : "liggghts";
    }
    return json::dump(j, json::Digits::g10) + "\n";
  }
  if (!bin)
    return fmt::format("LIGGGHTS repose deck: {} spheres, dt {:.4g} s -> {}/in.repose (run: {}/run.sh [RANKS])\n", x.particles,
                       x.time_step_s, dir, dir);
  return fmt::format("LIGGGHTS soil-bin deck: {} spheres ({}), dt {:.4g} s, {} drive steps -> {}/in.bin (run: {}/run.sh [RANKS])\n",
                     x.particles, bed_by_terra ? "terra's settled bed" : "placed and settled by LIGGGHTS", x.time_step_s,
                     x.drive_steps, dir, dir);
}

auto repose_import_report(const ReposeResult& r, const std::string& scale, bool json) -> std::string {
  if (json) {
    json::Value j;
    j["engine"] = "liggghts";
    j["experiment"] = "repose";
    j["scale"] = scale;
    j["particles"] = r.particles;
    j["silhouette_angle_mean_deg"] = r.silhouette_angle_deg;
    j["silhouette_angle_sd_deg"] = r.silhouette_angle_sd_deg;
    j["wall_seconds"] = r.wall_seconds;
    return json::dump(j, json::Digits::g10) + "\n";
  }
  return fmt::format("LIGGGHTS repose ({} scale): {} spheres, side silhouette {:.3f} +- {:.3f} deg (4 views, 8 flanks)\n", scale,
                     r.particles, r.silhouette_angle_deg, r.silhouette_angle_sd_deg);
}

}  // namespace terra::dem
