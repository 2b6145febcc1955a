// The soil-bin run (bin.hpp).
#include "terra/dem/bin.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "terra/core/scalar.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::dem {

namespace {

constexpr double gravity = standard_gravity;  // terra/core/scalar.hpp

auto num(double v) -> std::string { return fmt::format("{}", v); }

// Mean and sample standard deviation.
auto mean_sd(const std::vector<double>& v) -> std::pair<double, double> {
  if (v.empty()) return {0.0, 0.0};
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double q = 0.0;
  for (double x : v) q += (x - m) * (x - m);
  return {m, v.size() > 1 ? std::sqrt(q / static_cast<double>(v.size() - 1)) : 0.0};
}

}  // namespace

auto t_quantile_975(double dof) -> double {
  // t(0.975, k), k = 1..30 (exact to the digits shown)
  static constexpr double table[30] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                       2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                       2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (!(dof >= 1.0)) raise_field("t quantile dof", num(dof), "must be >= 1");
  if (dof < 31.0) return table[static_cast<int>(std::floor(dof)) - 1];  // floor: the conservative side
  // Cornish–Fisher: t ≈ z + (z³ + z)/(4k) + (5z⁵ + 16z³ + 3z)/(96k²) (Abramowitz & Stegun 26.7.5)
  const double z = 1.959964;
  return z + (z * z * z + z) / (4.0 * dof) + (5.0 * std::pow(z, 5) + 16.0 * z * z * z + 3.0 * z) / (96.0 * dof * dof);
}

auto drift_test(const std::vector<double>& x, const std::vector<double>& y) -> DriftTest {
  DriftTest d;
  d.samples = std::min(x.size(), y.size());
  const std::size_t n = d.samples;
  if (n < 3) return d;
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  if (!(sxx > 0.0)) return d;
  d.slope = sxy / sxx;
  std::vector<double> e(n);
  double see = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    e[i] = y[i] - my - d.slope * (x[i] - mx);
    see += e[i] * e[i];
  }
  double lag = 0.0;
  for (std::size_t i = 1; i < n; ++i) lag += e[i] * e[i - 1];
  const double rho = see > 0.0 ? std::max(0.0, lag / see) : 0.0;
  // Santer et al. (2000) Eq. 6: n_eff = n (1 − ρ₁)/(1 + ρ₁); the slope's variance s²/Sxx with s² = SSE/(n_eff − 2)
  d.n_eff = std::max(3.0, static_cast<double>(n) * (1.0 - rho) / (1.0 + rho));
  const double se = std::sqrt(see / (d.n_eff - 2.0) / sxx);
  const double window = x[n - 1] - x[0];
  d.drift = d.slope * window;
  d.drift_ci = t_quantile_975(d.n_eff - 2.0) * se * std::abs(window);
  d.steady = std::abs(d.drift) <= d.drift_ci;
  return d;
}

auto BinSettings::smoke() -> BinSettings {
  BinSettings s;
  s.sand = SandBedSettings::smoke();
  s.sand.length = 1.2;
  s.speed = 2.0;
  s.start_x = 0.25;
  s.end_x = 0.9;
  return s;
}

auto BinSettings::default_scale() -> BinSettings {
  BinSettings s;
  s.sand = SandBedSettings::default_scale();
  return s;
}

auto BinSettings::paper_scale() -> BinSettings {
  BinSettings s;
  s.sand = SandBedSettings::paper_scale();
  s.start_x = 0.5;
  s.end_x = 4.5;
  return s;
}

void validate(const BinSettings& s) {
  validate(s.sand);
  check_rows(s);
  if (!(s.tire_mass * gravity <= s.load))
    raise_field("tire_mass", num(s.tire_mass), fmt::format("its weight must not exceed the load {} N", s.load));
  if (!(s.start_x < s.end_x && s.end_x < s.sand.length))
    raise_field("start_x / end_x", fmt::format("{} / {}", s.start_x, s.end_x),
                fmt::format("must satisfy 0 < start < end < bin length {} m", s.sand.length));
  if (!(0.5 * s.speed * s.drive_ramp_time <= s.steady_from * (s.end_x - s.start_x)))
    raise_field("drive_ramp_time", num(s.drive_ramp_time),
                fmt::format("must end before the steady phase: its distance v t / 2 = {:.4g} m must be <= steady from x drive "
                            "distance = {:.4g} m",
                            0.5 * s.speed * s.drive_ramp_time, s.steady_from * (s.end_x - s.start_x)));
}

auto tire_outer_radius(const TriangleMesh& tire) -> double {
  double r = 0.0;
  for (const Vec3& v : tire.vertices) r = std::max(r, std::hypot(v.x, v.z));
  return r;
}

auto tire_half_width(const TriangleMesh& tire) -> double {
  double h = 0.0;
  for (const Vec3& v : tire.vertices) h = std::max(h, std::abs(v.y));
  return h;
}

auto tire_start_height(const ParticleStore& p, double x, double r, double half_width, double reference_z) -> double {
  double z_start = reference_z;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& c = p.position[i];
    const double reach = r + p.radius[i];
    const double dx = c.x - x;
    if (std::abs(c.y) > half_width + p.radius[i] || std::abs(dx) >= reach) continue;
    z_start = std::max(z_start, c.z + std::sqrt(reach * reach - dx * dx));
  }
  return z_start + 0.002;
}

auto steady_start_x(const BinSettings& s, double x_drive) -> double { return x_drive + s.steady_from * (s.end_x - x_drive); }

auto steady_verdict(const DriftTest& pull, const DriftTest& sinkage) -> bool { return pull.steady && sinkage.steady; }

auto run_bin(const BinSettings& s, const TriangleMesh& tire, const SettledBed& bed, const BinProgress& progress,
             const std::string& monitor_csv) -> BinResult {
  const auto wall_t0 = std::chrono::steady_clock::now();
  validate(s);
  if (tire.triangles.empty()) raise_field("tire", "0 triangles", "must be a closed mesh");
  const double r = tire_outer_radius(tire);
  if (!(r > 0.0 && r < 0.5 * s.sand.length)) raise_field("tire radius", num(r), "must be > 0 and < half the bin length");

  Engine e = make_bin_engine(s.sand);
  e.load_checkpoint(bed.checkpoint);
  const double t0 = e.time();
  BinResult res;
  res.particles = e.size();
  res.surface_z_m = sand_surface_height(e.particles(), s.sand);
  res.reference_z_m = res.surface_z_m + r;
  res.time_step_s = bed.time_step_s;
  const double dt = bed.time_step_s;
  const double W = s.load;
  const double m = s.tire_mass;

  // The tire 2 mm above the highest centre height at which a cylinder of radius r over its width
  // could touch a sphere (so that the lowering finds z_touch from above).
  Vec3 centre{s.start_x, 0.0, tire_start_height(e.particles(), s.start_x, r, tire_half_width(tire), res.reference_z_m)};
  TriangleMesh placed = tire;
  for (Vec3& v : placed.vertices) v += centre;
  const std::size_t tm = e.add_mesh(placed, centre, rubber_material, true, "tire");
  const double omega = s.speed / ((1.0 - s.slip) * r);
  res.omega_rad_s = omega;

  std::ofstream csv;
  if (!monitor_csv.empty()) {
    csv.open(monitor_csv, std::ios::trunc);
    if (!csv) raise(errc::io, fmt::format("{}: cannot write monitor file", monitor_csv));
    csv << "t_s,x_m,z_m,drawbar_pull_N,vertical_force_N,torque_Nm,sinkage_m,stage\n";
  }
  double next_sample = 0.0;
  auto sample = [&](int stage) {
    const double t = e.time() - t0;
    if (t + 1e-12 < next_sample) return false;
    next_sample += s.monitor_interval;
    const WallLoad& l = e.mesh_load(tm);
    const MeshWall& w = e.mesh(tm);
    BinSample b{t, w.point.x, w.point.z, l.force.x, l.force.z, -l.torque.y, res.reference_z_m - w.point.z, stage};
    res.series.push_back(b);
    if (csv.is_open()) {
      csv << fmt::format("{:.6f},{:.6f},{:.6f},{:.6g},{:.6g},{:.6g},{:.6g},{}\n", b.t, b.x, b.z, b.force_x, b.force_z,
                         b.torque, b.sinkage, stage);
      csv.flush();
    }
    if (progress) progress(stage == 2 ? "lower" : "drive", t, b.x);
    return true;
  };

  // Stage 2: lower at constant speed until the sand carries W, then free and damped until at rest.
  double vz = -s.lower_speed;
  e.set_mesh_motion(tm, {0.0, 0.0, vz}, {});
  e.prepare();
  bool carried = false;
  bool touched = false;
  double free_since = -1.0;
  double fz_sum = 0.0, vz_sum = 0.0;
  std::size_t window = 0;
  for (;;) {
    e.step(dt);
    const double fz = e.mesh_load(tm).force.z;
    const double t = e.time() - t0;
    if (!touched && fz > 0.0) {
      touched = true;
      res.touch_z_m = e.mesh(tm).point.z;  // the forces are those at the moved pose
    }
    if (!carried) {
      if (fz >= W) {
        carried = true;
        free_since = t;
      }
    } else {
      const double c = m / s.lower_time_constant;
      vz += dt * (fz - W - c * vz) / m;
    }
    e.set_mesh_motion(tm, {0.0, 0.0, vz}, {});
    fz_sum += fz;
    vz_sum += vz;
    ++window;
    if (sample(2)) {
      const double fz_mean = fz_sum / static_cast<double>(window);
      const double vz_mean = vz_sum / static_cast<double>(window);
      fz_sum = vz_sum = 0.0;
      window = 0;
      if (carried && t - free_since >= 0.05 && std::abs(vz_mean) < s.rest_velocity && std::abs(fz_mean - W) < 0.05 * W) break;
    }
    if (t > s.max_lower_time)
      raise(errc::no_convergence,
            fmt::format("bin: the tire is not at rest under {} N by max lower time = {} s (vertical force {:.4g} N, "
                        "vertical speed {:.3g} m/s)",
                        W, s.max_lower_time, fz, vz));
  }
  res.lowered_sinkage_m = res.reference_z_m - e.mesh(tm).point.z;
  res.lowered_sinkage_touch_m = res.touch_z_m - e.mesh(tm).point.z;

  // Stage 3: drive.
  res.t_drive_s = e.time() - t0;
  const double x_drive = e.mesh(tm).point.x;
  const double x_steady = steady_start_x(s, x_drive);
  const double grain = 2.0 * s.sand.radius;
  const double cell = s.flow_cell > 0.0 ? s.flow_cell : grain;
  const double slab = s.flow_slab > 0.0 ? s.flow_slab : grain;
  FlowField& f = res.flow;
  f.cell = cell;
  f.x0 = -1.5 * r;
  f.nx = static_cast<int>(std::ceil(3.0 * r / cell));
  f.nz = static_cast<int>(std::ceil((res.surface_z_m + 0.25 * r) / cell));
  f.vx.assign(static_cast<std::size_t>(f.nx * f.nz), 0.0);
  f.vz.assign(f.vx.size(), 0.0);
  f.hits.assign(f.vx.size(), 0);
  const auto flow_every = static_cast<std::uint64_t>(std::max(1.0, std::round(2e-3 / dt)));
  double sum_fx = 0.0, sum_fz = 0.0, sum_t = 0.0, sum_z = 0.0;
  std::size_t steady_steps = 0;
  std::vector<double> sx, sz, st, ss;
  std::uint64_t k = 0;
  const double cd = s.drive_time_constant > 0.0 ? m / s.drive_time_constant : 0.0;
  // The grains whose paths are followed: in the mid-plane slab, within 4 grain diameters of the
  // surface, where the tire passes in its steady phase (0.3 r past its start, 0.3 r short of the
  // end); by id (the engine may reorder its particles).
  std::vector<std::uint32_t> followed;
  {
    const ParticleStore& p = e.particles();
    const double x_lo = x_steady + 0.3 * r;
    const double x_hi = s.end_x - 0.3 * r;
    std::vector<std::uint32_t> pool;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3& x = p.position[i];
      if (std::abs(x.y) <= slab && x.x >= x_lo && x.x <= x_hi && x.z >= res.surface_z_m - 4.0 * grain) pool.push_back(e.ids()[i]);
    }
    std::sort(pool.begin(), pool.end());
    const std::size_t keep = std::min<std::size_t>(pool.size(), 400);
    for (std::size_t q = 0; q < keep; ++q) followed.push_back(pool[q * pool.size() / keep]);
    res.trajectories.resize(followed.size());
  }
  auto follow = [&] {
    const ParticleStore& p = e.particles();
    for (std::size_t q = 0; q < followed.size(); ++q) {
      const Vec3& x = p.position[e.index_of(followed[q])];
      res.trajectories[q].x.push_back(x.x);
      res.trajectories[q].z.push_back(x.z);
    }
  };
  follow();
  // v and ω from rest as 3 s² − 2 s³ over the ramp time (the slip is i throughout).
  auto ramp = [&](double t) {
    if (!(s.drive_ramp_time > 0.0)) return 1.0;
    const double q = std::clamp((t - res.t_drive_s) / s.drive_ramp_time, 0.0, 1.0);
    return q * q * (3.0 - 2.0 * q);
  };
  double rf = ramp(e.time() - t0 + 0.5 * dt);  // the speed over the coming step (its midpoint)
  e.set_mesh_motion(tm, {rf * s.speed, 0.0, vz}, {0.0, rf * omega, 0.0});
  // The means of each monitor interval of the steady phase, for the steady-state test.
  std::vector<double> block_x, block_dp, block_z;
  double b_x = 0.0, b_dp = 0.0, b_z = 0.0, b_end = 0.0;
  std::size_t b_n = 0;
  while (e.mesh(tm).point.x < s.end_x) {
    e.step(dt);
    const WallLoad& l = e.mesh_load(tm);
    vz += dt * (l.force.z - W - cd * vz) / m;
    rf = ramp(e.time() - t0 + 0.5 * dt);
    e.set_mesh_motion(tm, {rf * s.speed, 0.0, vz}, {0.0, rf * omega, 0.0});
    const MeshWall& w = e.mesh(tm);
    if (e.steps() % flow_every == 0) follow();
    const bool steady = w.point.x >= x_steady;
    if (steady) {
      if (steady_steps == 0) res.t_steady_s = e.time() - t0;
      sum_fx += l.force.x;
      sum_fz += l.force.z;
      sum_t += -l.torque.y;
      sum_z += res.reference_z_m - w.point.z;
      if (steady_steps == 0) b_end = res.t_steady_s + s.monitor_interval;
      ++steady_steps;
      b_x += w.point.x;
      b_dp += l.force.x;
      b_z += res.reference_z_m - w.point.z;
      ++b_n;
      if (e.time() - t0 + 1e-12 >= b_end) {  // a whole interval: its means
        block_x.push_back(b_x / static_cast<double>(b_n));
        block_dp.push_back(b_dp / static_cast<double>(b_n));
        block_z.push_back(b_z / static_cast<double>(b_n));
        b_x = b_dp = b_z = 0.0;
        b_n = 0;
        b_end += s.monitor_interval;
      }
      if (k++ % flow_every == 0) {
        const ParticleStore& p = e.particles();
        for (std::size_t i = 0; i < p.size(); ++i) {
          const Vec3& x = p.position[i];
          if (std::abs(x.y) > slab) continue;
          const int ci = static_cast<int>(std::floor((x.x - w.point.x - f.x0) / cell));
          const int ck = static_cast<int>(std::floor(x.z / cell));
          if (ci < 0 || ck < 0 || ci >= f.nx || ck >= f.nz) continue;
          const auto c = static_cast<std::size_t>(ck * f.nx + ci);
          f.vx[c] += p.velocity[i].x;
          f.vz[c] += p.velocity[i].z;
          ++f.hits[c];
        }
      }
    }
    if (sample(3) && steady) {
      const BinSample& b = res.series.back();
      sx.push_back(b.force_x);
      sz.push_back(b.force_z);
      st.push_back(b.torque);
      ss.push_back(b.sinkage);
    }
    if (e.time() - t0 > res.t_drive_s + 10.0 * (s.end_x - x_drive) / s.speed + 1.0)
      raise(errc::internal, "bin: the drive did not reach its end");  // cannot happen: x advances by v dt
  }
  res.t_end_s = e.time() - t0;
  if (steady_steps == 0 || sx.empty())
    raise_field("steady from", num(s.steady_from), "leaves no steady samples: shorten it or lengthen the drive");
  const double n = static_cast<double>(steady_steps);
  res.drawbar_pull_N = sum_fx / n;
  res.vertical_force_N = sum_fz / n;
  res.torque_Nm = sum_t / n;
  res.sinkage_m = sum_z / n;
  res.drawbar_pull_sd_N = mean_sd(sx).second;
  res.vertical_force_sd_N = mean_sd(sz).second;
  res.torque_sd_Nm = mean_sd(st).second;
  res.sinkage_sd_m = mean_sd(ss).second;
  res.steady_samples = sx.size();
  res.sinkage_touch_m = res.sinkage_m - (res.reference_z_m - res.touch_z_m);
  res.pull_drift = drift_test(block_x, block_dp);
  res.sinkage_drift = drift_test(block_x, block_z);
  res.steady = steady_verdict(res.pull_drift, res.sinkage_drift);
  for (std::size_t c = 0; c < f.vx.size(); ++c)
    if (f.hits[c] > 0) {
      f.vx[c] /= f.hits[c];
      f.vz[c] /= f.hits[c];
    }

  // The side view and the final state.
  const ParticleStore& p = e.particles();
  const double zs = res.surface_z_m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    if (std::abs(x.y) > slab) continue;
    const int level = x.z + p.radius[i] > zs + grain ? 1 : x.z > zs - grain ? 0 : -1;
    res.side.push_back({x.x, x.z, level});
  }
  follow();  // the last point of each path, and where it ends
  for (std::size_t q = 0; q < followed.size(); ++q) {
    const std::size_t i = e.index_of(followed[q]);
    res.trajectories[q].level = p.position[i].z + p.radius[i] > zs + grain ? 1 : p.position[i].z > zs - grain ? 0 : -1;
  }
  res.final_particles = p;
  res.final_ids.assign(e.ids().begin(), e.ids().end());
  res.final_tire = tire;
  const MeshWall& w = e.mesh(tm);
  for (Vec3& v : res.final_tire.vertices) v = w.point + mul(w.rotation, v);
  res.steps = e.steps();
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0).count();
  return res;
}

void write_flow_vtk(const std::string& path, const FlowField& f, double y_mid) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream o(tmp, std::ios::trunc);
    if (!o) raise(errc::io, fmt::format("{}: cannot write VTK file", tmp));
    o << "# vtk DataFile Version 3.0\nterra soil bin: mid-plane sand velocity (ground frame), x relative to the tire\n"
      << "ASCII\nDATASET STRUCTURED_POINTS\n"
      << fmt::format("DIMENSIONS {} 1 {}\nORIGIN {} {} {}\nSPACING {} {} {}\n", f.nx, f.nz, f.x0 + 0.5 * f.cell, y_mid,
                     0.5 * f.cell, f.cell, f.cell, f.cell)
      << fmt::format("POINT_DATA {}\nVECTORS velocity double\n", f.nx * f.nz);
    for (std::size_t c = 0; c < f.vx.size(); ++c) o << fmt::format("{:.6g} 0 {:.6g}\n", f.vx[c], f.vz[c]);
    o << "SCALARS samples int 1\nLOOKUP_TABLE default\n";
    for (std::uint32_t h : f.hits) o << h << '\n';
    if (!o) raise(errc::io, fmt::format("{}: write failed", tmp));
  }
  runtime::commit_durably(tmp, path);
}

}  // namespace terra::dem
