// The angle-of-repose test by the cylinder method (repose.hpp; seed §3.3.1, Fig. 6).
//
// Sequence of one run:
//  1. Fill. N = π r² h φ / V̄ spheres (the seed's N = π r² h ρ_bulk / m with ρ_bulk = φ ρ) are
//     placed by random sequential addition (fill.hpp, std::mt19937_64 seeded with the run's seed)
//     in a column of the cylinder's cross-section, at solid fraction insert_fraction of the space
//     their centres may take; the column is taller than fill_height (the insertion is looser than
//     the poured sand), and the cylinder wall is extended to the top of that column for the fill
//     (the 250 mm of the real cylinder only matter if sand reaches them; it does not).
//     With fill_static_friction / fill_rolling_friction >= 0 the sand–sand pair has that
//     friction until the lift (a denser preparation), the sand's own from then on.
//  2. Settle under gravity until the kinetic-energy criterion holds (seed Fig. 9: the energy
//     rises as the column falls, decays, and levels off near zero): KE / N < lift_energy_ratio ×
//     m̄ g R̄, checked every millisecond of simulated time once the column's top could have
//     fallen its height (t >= √(2 H / g); before that the energy is still rising from zero).
//     (The first fill of fill_from_settled, which only measures the settled height, uses
//     settle_energy_ratio.) With lift_time >= 0 the lift starts at that time instead (to the
//     millisecond check; 0: at once, the column still falling).
//  3. Lift the cylinder at lift_speed until its bottom rim is above every sphere's top, then stop
//     it; let the heap come to rest (KE / N < settle_energy_ratio × m̄ g R̄, and at least √(2 h / g)
//     after the lift).
//  4. Measure (measure_heap below): the free surface is the highest sphere top in each cell of a
//     square grid over the floor (cell edge one mean diameter), each cell giving the point
//     (r, z) of its highest sphere, r its centre's distance from the cylinder axis. The heap's
//     foot radius is where the azimuthal mean of the surface — rings one diameter wide, empty
//     cells counting as height 0 — first falls below one diameter (less than a monolayer)
//     outside the highest ring (a heap no ring of which reaches one diameter is flat: 0°). The
//     line z = a − b r is fitted by least squares to the surface points with r in
//     [fit_inner, fit_outer] × foot radius (all azimuths together; this leaves out the rounded
//     top left by the collapsing column and the loose toe), and the angle is atan(b).
// Time step: dt = rayleigh_fraction × the Rayleigh time of the smallest sphere (integrator.hpp).
#include "terra/dem/repose.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <atomic>
#include <tuple>
#include <utility>

#include "terra/dem/engine.hpp"
#include "terra/dem/fill.hpp"
#include "terra/dem/integrator.hpp"
#include "terra/dem/monitor.hpp"
#include "terra/core/scalar.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/jobs.hpp"

namespace terra::dem {

namespace {

constexpr double gravity = standard_gravity;  // terra/core/scalar.hpp

auto num(double v) -> std::string { return fmt::format("{}", v); }

void require(bool ok, std::string_view field, double value, std::string_view rule) {
  if (!ok) raise_field(field, num(value), rule);
}

auto finite_positive(double v) -> bool { return v > 0.0 && std::isfinite(v); }

// Mean sphere volume for radii uniform in R (1 ± s): (4/3) π R³ E[(1 + u)³] = (4/3) π R³ (1 + s²).
auto mean_volume(const ReposeSettings& s) -> double {
  return 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius * (1.0 + s.radius_spread * s.radius_spread);
}

struct HeapFit {
  double angle_deg = 0.0;
  double r2 = 0.0;
  double intercept = 0.0;
  double r_min = 0.0;
  double r_max = 0.0;
  std::size_t points = 0;
  double height = 0.0;
  double foot = 0.0;
  std::vector<double> surface_r;
  std::vector<double> surface_z;
  std::vector<double> profile_r;
  std::vector<double> profile_z;
};

// The free surface on a square grid of cell edge d (one mean diameter) centred on the axis:
// per cell the highest sphere top and its centre's distance from the axis.
struct SurfaceCell {
  double r = 0.0;
  double z = -1.0;  // < 0: empty
};

auto surface_cells(const ParticleStore& p, double d, double half_width, int& n_side) -> std::vector<SurfaceCell> {
  n_side = 2 * static_cast<int>(std::ceil(half_width / d)) + 1;  // odd: the axis in the middle cell
  const double lo = -0.5 * d * n_side;
  std::vector<SurfaceCell> cells(static_cast<std::size_t>(n_side) * n_side);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const int ix = static_cast<int>(std::floor((x.x - lo) / d));
    const int iy = static_cast<int>(std::floor((x.y - lo) / d));
    if (ix < 0 || iy < 0 || ix >= n_side || iy >= n_side) continue;
    SurfaceCell& c = cells[static_cast<std::size_t>(iy) * n_side + ix];
    const double top = x.z + p.radius[i];
    if (top > c.z) {
      c.z = top;
      c.r = std::hypot(x.x, x.y);
    }
  }
  return cells;
}

auto measure_heap(const ParticleStore& p, const ReposeSettings& s) -> HeapFit {
  const double d = 2.0 * s.radius;
  double reach = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) reach = std::max(reach, std::hypot(p.position[i].x, p.position[i].y));
  int n_side = 0;
  const std::vector<SurfaceCell> cells = surface_cells(p, d, reach + d, n_side);
  const double lo = -0.5 * d * n_side;

  // Ring profile: mean surface height per ring [k d, (k + 1) d) of cell centres, empty cells 0.
  const auto rings = static_cast<std::size_t>(std::ceil((reach + 2.0 * d) / d)) + 1;
  std::vector<double> sum(rings, 0.0);
  std::vector<double> cnt(rings, 0.0);
  for (int iy = 0; iy < n_side; ++iy)
    for (int ix = 0; ix < n_side; ++ix) {
      const double cx = lo + (ix + 0.5) * d;
      const double cy = lo + (iy + 0.5) * d;
      const auto k = static_cast<std::size_t>(std::hypot(cx, cy) / d);
      if (k >= rings) continue;
      const SurfaceCell& c = cells[static_cast<std::size_t>(iy) * n_side + ix];
      cnt[k] += 1.0;
      if (c.z > 0.0) sum[k] += c.z;
    }
  HeapFit h;
  for (std::size_t k = 0; k < rings; ++k)
    if (cnt[k] > 0.0) {
      h.profile_r.push_back(d * (static_cast<double>(k) + 0.5));
      h.profile_z.push_back(sum[k] / cnt[k]);
    }
  // The foot: the first ring past the profile's highest ring whose mean is below one diameter
  // (a flat, low-friction heap can leave the axis itself bare or low).
  std::size_t k_peak = 0;
  double peak = -1.0;
  for (std::size_t k = 0; k < rings; ++k)
    if (cnt[k] > 0.0 && sum[k] / cnt[k] > peak) {
      peak = sum[k] / cnt[k];
      k_peak = k;
    }
  std::size_t k_foot = rings;
  for (std::size_t k = k_peak + 1; k < rings; ++k)
    if (cnt[k] > 0.0 && sum[k] / cnt[k] < d) {
      k_foot = k;
      break;
    }
  h.foot = d * static_cast<double>(k_foot);
  h.r_min = s.fit_inner * h.foot;
  h.r_max = s.fit_outer * h.foot;

  // Least squares z = a + b r over the flank (sums about the means: no cancellation).
  std::vector<std::pair<double, double>> pts;
  for (const SurfaceCell& c : cells) {
    if (!(c.z > 0.0)) continue;
    pts.emplace_back(c.r, c.z);
    h.height = std::max(h.height, c.z);
  }
  std::sort(pts.begin(), pts.end());
  double mr = 0.0, mz = 0.0;
  std::size_t n = 0;
  for (const auto& [r, z] : pts) {
    h.surface_r.push_back(r);
    h.surface_z.push_back(z);
    if (r < h.r_min || r > h.r_max) continue;
    mr += r;
    mz += z;
    ++n;
  }
  h.points = n;
  if (peak < d) {  // no ring averages a monolayer: the sand spread flat, no slope to fit
    h.angle_deg = 0.0;
    h.r2 = 0.0;
    return h;
  }
  if (n < 5)
    raise(errc::no_convergence,
          fmt::format("repose: only {} surface cells on the heap's flank (foot radius {:.4g} m): too few to fit a slope", n,
                      h.foot));
  mr /= static_cast<double>(n);
  mz /= static_cast<double>(n);
  double srr = 0.0, srz = 0.0, szz = 0.0;
  for (const auto& [r, z] : pts) {
    if (r < h.r_min || r > h.r_max) continue;
    srr += (r - mr) * (r - mr);
    srz += (r - mr) * (z - mz);
    szz += (z - mz) * (z - mz);
  }
  const double b = srz / srr;
  h.intercept = mz - b * mr;
  h.r2 = szz > 0.0 ? srz * srz / (srr * szz) : 0.0;
  h.angle_deg = std::atan(-b) * 180.0 / std::numbers::pi;
  return h;
}

}  // namespace

auto silhouette_angle(const std::vector<double>& positions, const std::vector<double>& radii, double d, double fit_inner,
                      double fit_outer, int views) -> SilhouetteAngle {
  SilhouetteAngle out;
  const std::size_t n = radii.size();
  if (n == 0 || positions.size() != 3 * n || !(d > 0.0) || views < 1) return out;
  double reach = 0.0, r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    reach = std::max(reach, std::hypot(positions[3 * i], positions[3 * i + 1]) + radii[i]);
    r_max = std::max(r_max, radii[i]);
  }
  // A grain lying on the floor is not heap: the flank ends below the largest grain's diameter.
  const double layer = std::max(d, 2.0 * r_max);
  const int half = static_cast<int>(std::ceil(reach / d)) + 1;
  const int bins = 2 * half + 1;  // bin j centred at s = (j − half) d
  std::vector<double> angles;
  for (int v = 0; v < views; ++v) {
    const double psi = std::numbers::pi * v / views;
    const double c = std::cos(psi), sn = std::sin(psi);
    std::vector<double> top(static_cast<std::size_t>(bins), 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const double si = positions[3 * i] * c + positions[3 * i + 1] * sn;
      const double zi = positions[3 * i + 2], ri = radii[i];
      const int j0 = std::max(0, static_cast<int>(std::ceil((si - ri) / d)) + half);
      const int j1 = std::min(bins - 1, static_cast<int>(std::floor((si + ri) / d)) + half);
      for (int j = j0; j <= j1; ++j) {
        const double ds = (j - half) * d - si;
        double& t = top[static_cast<std::size_t>(j)];
        t = std::max(t, zi + std::sqrt(std::max(0.0, ri * ri - ds * ds)));  // the disc's outline at the bin centre
      }
    }
    const auto peak = static_cast<int>(std::max_element(top.begin(), top.end()) - top.begin());
    if (top[static_cast<std::size_t>(peak)] < layer) continue;  // spread flat: no flank
    for (const int dir : {-1, 1}) {
      int foot = peak;
      while (foot + dir >= 0 && foot + dir < bins && top[static_cast<std::size_t>(foot)] >= layer) foot += dir;
      const double foot_s = std::abs((foot - half) * d);
      double ms = 0.0, mz = 0.0;
      std::vector<std::pair<double, double>> pts;
      for (int j = peak; j != foot; j += dir) {
        const double a = std::abs((j - half) * d);
        if (a < fit_inner * foot_s || a > fit_outer * foot_s) continue;
        pts.emplace_back(a, top[static_cast<std::size_t>(j)]);
        ms += a;
        mz += top[static_cast<std::size_t>(j)];
      }
      if (pts.size() < 3) continue;
      ms /= static_cast<double>(pts.size());
      mz /= static_cast<double>(pts.size());
      double sss = 0.0, ssz = 0.0;
      for (const auto& [a, z] : pts) sss += (a - ms) * (a - ms), ssz += (a - ms) * (z - mz);
      angles.push_back(std::atan(-ssz / sss) * 180.0 / std::numbers::pi);
    }
  }
  out.flanks = static_cast<int>(angles.size());
  if (angles.empty()) return out;
  for (double a : angles) out.mean_deg += a;
  out.mean_deg /= static_cast<double>(angles.size());
  double q = 0.0;
  for (double a : angles) q += (a - out.mean_deg) * (a - out.mean_deg);
  out.sd_deg = angles.size() > 1 ? std::sqrt(q / static_cast<double>(angles.size() - 1)) : 0.0;
  return out;
}

namespace {

// Mean surface height inside the cylinder (cells whose centre is within r − d of the axis).
auto fill_level(const ParticleStore& p, const ReposeSettings& s) -> double {
  const double d = 2.0 * s.radius;
  const double rc = 0.5 * s.cylinder_diameter;
  int n_side = 0;
  const std::vector<SurfaceCell> cells = surface_cells(p, d, rc, n_side);
  const double lo = -0.5 * d * n_side;
  double sum = 0.0;
  double cnt = 0.0;
  for (int iy = 0; iy < n_side; ++iy)
    for (int ix = 0; ix < n_side; ++ix) {
      if (std::hypot(lo + (ix + 0.5) * d, lo + (iy + 0.5) * d) > rc - d) continue;
      const SurfaceCell& c = cells[static_cast<std::size_t>(iy) * n_side + ix];
      sum += std::max(c.z, 0.0);
      cnt += 1.0;
    }
  return cnt > 0.0 ? sum / cnt : 0.0;
}

}  // namespace

auto ReposeSettings::coarse() -> ReposeSettings {
  ReposeSettings s;
  // The CI-sized test (README, "DEM angle of repose"): spheres of R = 2.5 mm instead of 2 mm in
  // the seed's 50 mm cylinder, filled to 50 mm instead of 150 mm (870 spheres instead of ~5300),
  // E = 5 MPa instead of 200 MPa (the Rayleigh step grows as 1/√E: 62 µs instead of 7.8 µs).
  // The lower fill also keeps the released column short (height/radius 2 instead of 6), below
  // the aspect ratios at which a collapsing column runs out into a flat deposit (Lube et al.
  // 2004), so the heap keeps the shape the contact parameters give it.
  s.radius = 0.0025;
  s.cylinder_height = 0.100;
  s.fill_height = 0.050;
  s.youngs_modulus = 5e6;
  // On steel the coarse test's Table 2 lies nearer the seed's than on a floor of the same sand
  // (rms 3.3° against 5.1°, 4 seeds a point; validation/dem/repose, "A floor of the same sand").
  s.floor_contact = Floor::steel;
  return s;
}

void validate(const ReposeSettings& s) {
  check_rows(s);
  require(finite_positive(s.cylinder_diameter) && s.cylinder_diameter > 4.0 * s.radius * (1.0 + s.radius_spread),
          "cylinder_diameter", s.cylinder_diameter, "must be > 4 sphere radii (m)");
  require(finite_positive(s.fill_height) && s.fill_height > 4.0 * s.radius && s.fill_height < s.cylinder_height, "fill_height",
          s.fill_height, fmt::format("must satisfy 4 sphere radii < h < {} (m, below the cylinder's top)", num(s.cylinder_height)));
  require(s.fit_inner >= 0.0 && s.fit_inner < s.fit_outer && s.fit_outer <= 1.0, "fit_inner", s.fit_inner,
          "must satisfy 0 <= fit_inner < fit_outer <= 1");
  for (const auto& [name, v] : {std::pair{"fill_static_friction", s.fill_static_friction}, std::pair{"fill_rolling_friction", s.fill_rolling_friction}})
    require(std::isfinite(v) && (v >= 0.0 || v == -1.0), name, v, "must be >= 0 (or -1: the sand's own)");
  require(std::isfinite(s.lift_time) && s.lift_time < s.max_time, "lift_time", s.lift_time,
          fmt::format("must be below the time cap max_time = {} s (simulated; < 0: by lift_energy_ratio)", num(s.max_time)));
  require(s.floor_contact == ReposeSettings::Floor::steel || s.floor_contact == ReposeSettings::Floor::sand, "floor_contact",
          static_cast<double>(static_cast<int>(s.floor_contact)), "must be steel or sand");
  require(s.threads >= 1 && s.threads <= 1024, "threads", s.threads, "must satisfy 1 <= threads <= 1024");
  check_contact(s.contact);
}

auto repose_particle_count(const ReposeSettings& s) -> std::size_t {
  validate(s);
  const double rc = 0.5 * s.cylinder_diameter;
  const double n = std::numbers::pi * rc * rc * s.fill_height * s.bulk_fraction / mean_volume(s);
  if (!(n >= 1.0 && n < 5e6)) raise_field("particles", num(n), "must satisfy 1 <= N < 5e6 (from the geometry)");
  return static_cast<std::size_t>(std::llround(n));
}

auto repose_fill_column(const ReposeSettings& s, std::size_t count) -> double {
  const double rc = 0.5 * s.cylinder_diameter;
  const double rmax = s.radius * (1.0 + s.radius_spread);
  return static_cast<double>(count) * mean_volume(s) / (s.insert_fraction * std::numbers::pi * (rc - rmax) * (rc - rmax)) +
         2.0 * rmax;
}

auto repose_fill(const ReposeSettings& s, std::uint64_t seed, std::size_t count) -> std::vector<FillSphere> {
  return fill_cylinder({0.0, 0.0, 0.5 * s.cylinder_diameter, 0.0, repose_fill_column(s, count)}, count, s.radius,
                       s.radius_spread, seed);
}

namespace {

// One run with `count` spheres; settle_only: stop after the settling (the fill height alone).
auto run_repose_count(const ReposeSettings& s, std::uint64_t seed, const ReposeProgress& progress,
                      const std::string& monitor_csv, double monitor_interval_s, std::size_t count, bool settle_only)
    -> ReposeResult {
  const auto wall_t0 = std::chrono::steady_clock::now();
  const double rc = 0.5 * s.cylinder_diameter;
  const double rmax = s.radius * (1.0 + s.radius_spread);

  // 1. Fill: a column of solid fraction insert_fraction of the space the centres may take.
  const double column = repose_fill_column(s, count);
  const std::vector<FillSphere> fill = repose_fill(s, seed, count);
  if (progress) progress("fill", 0.0);

  MaterialTable mt;
  const MaterialId sand = mt.add({s.youngs_modulus, s.poisson, s.density});
  const MaterialId steel = mt.add({s.wall_youngs_modulus, s.wall_poisson, s.wall_density});
  const PairProperties sand_pair{s.restitution, s.static_friction, s.rolling_friction};
  const PairProperties fill_pair{s.restitution, s.fill_static_friction >= 0.0 ? s.fill_static_friction : s.static_friction,
                                 s.fill_rolling_friction >= 0.0 ? s.fill_rolling_friction : s.rolling_friction};
  mt.set_pair(sand, sand, fill_pair);  // the preparation's friction; the sand's own from the lift on
  mt.set_pair(sand, steel, {s.wall_restitution, s.wall_static_friction, s.wall_rolling_friction});
  mt.set_pair(steel, steel, {s.wall_restitution, s.wall_static_friction, s.wall_rolling_friction});  // unused
  const MaterialId floor = mt.add({s.wall_youngs_modulus, s.wall_poisson, s.wall_density});  // steel, its own friction
  mt.set_pair(sand, floor, repose_floor_pair(s));

  EngineSettings es;
  es.gravity = {0.0, 0.0, -gravity};
  es.skin = 0.2 * s.radius;
  es.threads = s.threads;
  Engine eng(mt, es, chosen_contact(s.contact));
  for (std::size_t k = 0; k < fill.size(); ++k)
    eng.add_sphere(static_cast<std::uint32_t>(k), fill[k].x, fill[k].radius, sand);
  eng.add_plane({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, floor);
  CylinderWall tube;
  tube.point = {0.0, 0.0, 0.0};
  tube.axis = {0.0, 0.0, 1.0};
  tube.radius = rc;
  tube.length = std::max(s.cylinder_height, column + rmax);
  tube.material = steel;
  const std::size_t cyl = eng.add_cylinder(tube);

  const double dt = rayleigh_step(eng.particles(), mt, s.rayleigh_fraction);
  const auto check_every = static_cast<std::uint64_t>(std::max(1.0, std::round(1e-3 / dt)));
  const double ke_unit = s.density * mean_volume(s) * gravity * s.radius * static_cast<double>(count);  // N m̄ g R̄
  const double ke_limit = s.settle_energy_ratio * ke_unit;
  const double ke_lift = settle_only ? ke_limit : s.lift_energy_ratio * ke_unit;
  auto limit = [&](std::string_view stage) {
    if (eng.time() > s.max_time)
      raise(errc::no_convergence,
            fmt::format("repose: not at rest by max_time = {} s (stage {}, kinetic energy {:.3g} J, criterion {:.3g} J)",
                        s.max_time, stage, eng.kinetic_energy(), ke_limit));
  };
  // Step until done() holds at a check (every check_every steps).
  std::optional<MonitorCsv> monitor;
  if (!monitor_csv.empty()) monitor.emplace(monitor_csv, std::vector<std::string>{"floor", "cylinder"});
  double next_record = 0.0;
  auto record = [&] {
    if (!monitor || eng.time() < next_record) return;
    const std::array<WallLoad, 2> loads{eng.plane_load(0), eng.cylinder_load(cyl)};
    monitor->record(eng.time(), loads);
    next_record += monitor_interval_s * std::max(1.0, std::floor((eng.time() - next_record) / monitor_interval_s + 1.0));
  };
  auto run_until = [&](std::string_view stage, auto&& done) {
    for (;;) {
      for (std::uint64_t k = 0; k < check_every; ++k) {
        eng.step(dt);
        record();
      }
      if (progress) progress(stage, eng.time());
      if (done()) return;
      limit(stage);
    }
  };

  // 2. Settle.
  eng.prepare();
  const double t_fall = std::sqrt(2.0 * column / gravity);
  if (!settle_only && s.lift_time >= 0.0) {
    if (s.lift_time > 0.0) run_until("settle", [&] { return eng.time() >= s.lift_time; });
  } else {
    run_until("settle", [&] { return eng.time() >= t_fall && eng.kinetic_energy() < ke_lift; });
  }
  ReposeResult res;
  res.fill_height_m = fill_level(eng.particles(), s);
  eng.set_pair(sand, sand, sand_pair);
  res.lift_start_s = eng.time();
  res.lift_energy_ratio = eng.kinetic_energy() / ke_unit;
  if (settle_only) return res;

  // 3. Lift until the rim is above every sphere's top, then rest.
  eng.set_cylinder_velocity(cyl, {0.0, 0.0, s.lift_speed});
  auto top = [&] {
    double t = 0.0;
    const ParticleStore& p = eng.particles();
    for (std::size_t i = 0; i < p.size(); ++i) t = std::max(t, p.position[i].z + p.radius[i]);
    return t;
  };
  run_until("lift", [&] { return eng.cylinders()[cyl].point.z > top(); });
  eng.set_cylinder_velocity(cyl, {});
  const double t_lifted = eng.time();
  const double t_min_rest = std::sqrt(2.0 * s.fill_height / gravity);
  run_until("rest", [&] { return eng.time() - t_lifted >= t_min_rest && eng.kinetic_energy() < ke_limit; });

  // 4. Measure.
  HeapFit h = measure_heap(eng.particles(), s);
  res.angle_deg = h.angle_deg;
  res.fit_r2 = h.r2;
  res.fit_intercept_m = h.intercept;
  res.fit_r_min_m = h.r_min;
  res.fit_r_max_m = h.r_max;
  res.fit_points = h.points;
  res.heap_height_m = h.height;
  res.heap_radius_m = h.foot;
  res.particles = count;
  res.simulated_time_s = eng.time();
  res.steps = eng.steps();
  res.time_step_s = dt;
  res.surface_r = std::move(h.surface_r);
  res.surface_z = std::move(h.surface_z);
  res.profile_r_m = std::move(h.profile_r);
  res.profile_z_m = std::move(h.profile_z);
  const ParticleStore& p = eng.particles();
  // In id order (= fill order): the same for any thread count and independent of the re-sorting.
  res.positions.resize(3 * p.size());
  res.radii.resize(p.size());
  for (std::uint32_t id = 0; id < p.size(); ++id) {
    const std::size_t i = eng.index_of(id);
    res.positions[3 * id] = p.position[i].x;
    res.positions[3 * id + 1] = p.position[i].y;
    res.positions[3 * id + 2] = p.position[i].z;
    res.radii[id] = p.radius[i];
  }
  const SilhouetteAngle sil = silhouette_angle(res.positions, res.radii, 2.0 * s.radius, s.fit_inner, s.fit_outer);
  res.silhouette_angle_deg = sil.mean_deg;
  res.silhouette_angle_sd_deg = sil.sd_deg;
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0).count();
  return res;
}

}  // namespace

auto run_repose(const ReposeSettings& s, std::uint64_t seed, const ReposeProgress& progress,
                const std::string& monitor_csv, double monitor_interval_s) -> ReposeResult {
  const auto wall_t0 = std::chrono::steady_clock::now();
  validate(s);
  if (!monitor_csv.empty() && !(monitor_interval_s > 0.0 && std::isfinite(monitor_interval_s)))
    raise_field("monitor interval", num(monitor_interval_s), "must be > 0 (s)");
  std::size_t count = repose_particle_count(s);
  double first = 0.0;
  if (s.fill_from_settled) {
    first = run_repose_count(s, seed, progress, {}, monitor_interval_s, count, true).fill_height_m;
    if (!(first > 0.0)) raise(errc::no_convergence, "repose: the first fill has no height to count from");
    count = static_cast<std::size_t>(std::llround(static_cast<double>(count) * s.fill_height / first));
  }
  ReposeResult res = run_repose_count(s, seed, progress, monitor_csv, monitor_interval_s, count, false);
  res.first_fill_height_m = first;
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0).count();
  return res;
}

namespace {
// Mean and sample standard deviation (NaN for fewer than 2 values).
auto mean_and_sd(const std::vector<double>& v) -> std::pair<double, double> {
  double m = 0.0;
  for (double a : v) m += a;
  m /= static_cast<double>(v.size());
  if (v.size() < 2) return {m, std::nan("")};
  double ss = 0.0;
  for (double a : v) ss += (a - m) * (a - m);
  return {m, std::sqrt(ss / static_cast<double>(v.size() - 1))};
}
}  // namespace

auto run_repose_seeds(const ReposeSettings& settings, std::uint64_t first_seed, std::size_t seeds, std::size_t threads,
                      const ReposeSeriesProgress& progress, const std::string& monitor_prefix) -> ReposeSeries {
  if (!(seeds >= 1 && seeds <= 1000)) raise_field("seeds", fmt::format("{}", seeds), "must satisfy 1 <= seeds <= 1000");
  if (!(threads >= 1 && threads <= 1024)) raise_field("threads", fmt::format("{}", threads), "must satisfy 1 <= threads <= 1024");
  ReposeSettings st = settings;
  st.threads = static_cast<int>(runtime::threads_per_job(threads, seeds));
  validate(st);
  ReposeSeries out;
  out.runs.resize(seeds);
  std::atomic<std::size_t> done{0};
  runtime::for_each_parallel(seeds, threads, [&](std::size_t k) {
    const std::uint64_t seed = first_seed + k;
    const std::string monitor = monitor_prefix.empty() ? std::string{} : fmt::format("{}.seed{}.csv", monitor_prefix, seed);
    out.runs[k] = run_repose(st, seed, [&](std::string_view stage, double t) {
      if (progress) progress(seed, stage, t, done.load(), seeds);
    }, monitor);
    ++done;
  });
  std::vector<double> angles, silhouettes;
  for (const ReposeResult& r : out.runs) angles.push_back(r.angle_deg), silhouettes.push_back(r.silhouette_angle_deg);
  std::tie(out.angle_mean_deg, out.angle_sd_deg) = mean_and_sd(angles);
  std::tie(out.silhouette_mean_deg, out.silhouette_sd_deg) = mean_and_sd(silhouettes);
  return out;
}

}  // namespace terra::dem
