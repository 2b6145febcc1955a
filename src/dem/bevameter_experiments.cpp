// The virtual bevameter's experiments (bevameter.hpp): the plate-sinkage and direct-shear runs on
// a settled bed, and the meshes of their plates and shear tray. The fits are terra::bevameter's;
// the settings, the run store and the whole test (bevameter.cpp) call these.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "terra/core/error.hpp"
#include "terra/dem/bevameter.hpp"
#include "terra/dem/engine.hpp"

#include "bevameter_detail.hpp"

namespace terra::dem {

namespace {

using clock_type = std::chrono::steady_clock;

auto seconds_since(clock_type::time_point t0) -> double {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

// --- binning ---------------------------------------------------------------------------------------

/// Means of samples in bins of width h from lo.
struct Bins {
  double lo = 0.0;
  double h = 1.0;
  std::vector<double> sum, sum2, sum3;
  std::vector<std::size_t> count;
  void add(double x, double a, double b = 0.0, double c = 0.0) {
    if (!(x >= lo)) return;
    const auto k = static_cast<std::size_t>((x - lo) / h);
    if (k >= count.size()) {
      count.resize(k + 1, 0);
      sum.resize(k + 1, 0.0);
      sum2.resize(k + 1, 0.0);
      sum3.resize(k + 1, 0.0);
    }
    ++count[k];
    sum[k] += a;
    sum2[k] += b;
    sum3[k] += c;
  }
  [[nodiscard]] auto centre(std::size_t k) const -> double { return lo + (static_cast<double>(k) + 0.5) * h; }
};

// --- geometry ----------------------------------------------------------------------------------------

void translate(TriangleMesh& m, const Vec3& d) {
  for (Vec3& v : m.vertices) v += d;
}

auto mean_grain_diameter(const SandBedSettings& b) -> double { return 2.0 * b.radius; }


/// The material of the shear tray's body (lid, inner skins, grousers): rigid as steel, with the
/// sand–sand contact parameters (a sand-coated face, as shear plates are sand-papered). The bin's
/// third slot (rubber, unused by the bevameter) holds it in the bevameter's own engines; the bed
/// does not depend on it (bed_key).
constexpr MaterialId rough_material = rubber_material;


}  // namespace

namespace detail {
auto restored_engine(const BevameterSettings& s, const SettledBed& bed, int threads) -> Engine {
  SandBedSettings bs = s.bed;
  bs.threads = threads;
  bs.rubber_youngs_modulus = bs.wall_youngs_modulus;
  bs.rubber_poisson = bs.wall_poisson;
  bs.rubber_density = bs.wall_density;
  bs.rubber_restitution = bs.restitution;
  bs.rubber_static_friction = bs.static_friction;
  bs.rubber_rolling_friction = bs.rolling_friction;
  Engine e = make_bin_engine(bs);
  e.load_checkpoint(bed.checkpoint);
  return e;
}
}  // namespace detail

using detail::report;
using detail::restored_engine;

// --- meshes ------------------------------------------------------------------------------------------

auto box_mesh(const Vec3& lo, const Vec3& hi) -> TriangleMesh {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back({(k & 1) ? hi.x : lo.x, ((k >> 1) & 1) ? hi.y : lo.y, ((k >> 2) & 1) ? hi.z : lo.z});
  // vertex k = (x, y, z) bits; each face a quad counter-clockwise seen from outside
  const std::uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

void append_mesh(TriangleMesh& a, const TriangleMesh& b) {
  const auto base = static_cast<std::uint32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

auto make_shear_tray(const BevameterSettings& s, double top) -> ShearTray {
  const double L = s.shear_length;
  const double B = s.shear_width;
  const double h = s.grouser_height;
  const double t = s.wall_thickness;
  const double to = 0.5 * t;  // each wall: an outer skin and an inner skin of t/2
  ShearTray tray;
  // The body, inside the outer skins: the lid block from the lid's bottom face (z = 0) up, the
  // walls' inner skins below it, and the grousers across between them.
  append_mesh(tray.body, box_mesh({-0.5 * L + to, -0.5 * B + to, 0.0}, {0.5 * L - to, 0.5 * B - to, top}));
  append_mesh(tray.body, box_mesh({-0.5 * L + to, -0.5 * B + to, -h}, {0.5 * L - to, -0.5 * B + t, 0.0}));
  append_mesh(tray.body, box_mesh({-0.5 * L + to, 0.5 * B - t, -h}, {0.5 * L - to, 0.5 * B - to, 0.0}));
  append_mesh(tray.body, box_mesh({-0.5 * L + to, -0.5 * B + t, -h}, {-0.5 * L + t, 0.5 * B - t, 0.0}));
  append_mesh(tray.body, box_mesh({0.5 * L - t, -0.5 * B + t, -h}, {0.5 * L - to, 0.5 * B - t, 0.0}));
  const double inner = L - 2.0 * t;
  const auto gaps = std::max<long>(1, std::lround(inner / s.grouser_spacing));
  for (long k = 1; k < gaps; ++k) {
    const double x = -0.5 * L + t + inner * static_cast<double>(k) / static_cast<double>(gaps);
    append_mesh(tray.body, box_mesh({x - 0.5 * t, -0.5 * B + t, -h}, {x + 0.5 * t, 0.5 * B - t, 0.0}));
  }
  // The outer skins, full height: the front (x = +L/2), and the sides with the rear.
  tray.front = box_mesh({0.5 * L - to, -0.5 * B, -h}, {0.5 * L, 0.5 * B, top});
  append_mesh(tray.sides, box_mesh({-0.5 * L, -0.5 * B, -h}, {0.5 * L - to, -0.5 * B + to, top}));
  append_mesh(tray.sides, box_mesh({-0.5 * L, 0.5 * B - to, -h}, {0.5 * L - to, 0.5 * B, top}));
  append_mesh(tray.sides, box_mesh({-0.5 * L, -0.5 * B + to, -h}, {-0.5 * L + to, 0.5 * B - to, top}));
  return tray;
}

// --- plate sinkage -----------------------------------------------------------------------------------

auto run_plates(const BevameterSettings& s, const SettledBed& bed, const std::vector<PlateSpec>& plates, int threads,
                const BevameterProgress& progress) -> std::vector<SinkageCurve> {
  const auto t0 = clock_type::now();
  std::string run = "plates";
  for (const PlateSpec& q : plates) run += fmt::format(" {}{}", q.width, q.speed < s.sinkage_speed ? "/2" : "");
  run += " m";
  Engine e = restored_engine(s, bed, threads);
  const SandBedSettings& b = s.bed;
  const double R = b.radius;
  const double surface = sand_surface_height(e.particles(), b);
  const double z0 = surface + R;                        // the plates' bottoms at the start
  const double height = 2.0 * s.max_sinkage + 6.0 * R;  // their tops stay above the (heaved) sand
  std::vector<std::size_t> mesh;
  for (const PlateSpec& q : plates) {
    const double l = s.plate_aspect * q.width;
    mesh.push_back(e.add_mesh(box_mesh({q.x - 0.5 * q.width, -0.5 * l, z0}, {q.x + 0.5 * q.width, 0.5 * l, z0 + height}),
                              {q.x, 0.0, z0}, steel_material, true, "bevameter plate"));
    e.set_mesh_motion(mesh.back(), {0.0, 0.0, -q.speed}, {});
  }
  const double dt = rayleigh_step(e.particles(), e.materials(), b.rayleigh_fraction);
  std::vector<Bins> bins(plates.size());
  std::vector<bool> done(plates.size(), false);
  std::vector<std::uint64_t> steps_of(plates.size(), 0);
  for (Bins& bb : bins) {
    bb.lo = -R;
    bb.h = 0.25 * R;
  }
  e.prepare();
  const double total = s.max_sinkage + R;
  std::uint64_t steps = 0;
  for (std::size_t left = plates.size(); left > 0;) {
    e.step(dt);
    ++steps;
    double least = 1.0;
    for (std::size_t i = 0; i < plates.size(); ++i) {
      if (done[i]) continue;
      const double z = surface - e.mesh(mesh[i]).point.z;
      bins[i].add(z, e.mesh_load(mesh[i]).force.z / (plates[i].width * s.plate_aspect * plates[i].width));
      least = std::min(least, (z + R) / total);
      if (z >= s.max_sinkage) {  // this plate is through: it stops where it is
        done[i] = true;
        steps_of[i] = steps;
        e.set_mesh_motion(mesh[i], {}, {});
        --left;
      }
    }
    if (steps % 500 == 0) report(progress, run, "push", least);
  }
  const double d = mean_grain_diameter(b);
  std::vector<SinkageCurve> out;
  for (std::size_t i = 0; i < plates.size(); ++i) {
    SinkageCurve c;
    c.width_m = plates[i].width;
    c.length_m = s.plate_aspect * plates[i].width;
    c.speed_m_s = plates[i].speed;
    c.x_m = plates[i].x;
    for (std::size_t k = 0; k < bins[i].count.size(); ++k) {
      if (bins[i].count[k] == 0) continue;
      const double z = bins[i].centre(k);
      const double p = bins[i].sum[k] / static_cast<double>(bins[i].count[k]);
      c.sinkage_m.push_back(z);
      c.pressure_Pa.push_back(p);
      if (z >= s.fit_min_sinkage && z <= s.max_sinkage && p > 0.0)
        c.max_inertial_number = std::max(c.max_inertial_number, c.speed_m_s / c.width_m * d * std::sqrt(b.density / p));
    }
    c.simulated_s = static_cast<double>(steps_of[i]) * dt;
    c.steps = steps_of[i];
    c.run_particles = e.size();
    c.wall_seconds = seconds_since(t0);
    out.push_back(std::move(c));
  }
  report(progress, run, "done", 1.0);
  return out;
}

// --- direct shear ------------------------------------------------------------------------------------

namespace {

/// One tray of a shear run: its meshes, its servo, and where it is in press → hold → drag → done.
struct Tray {
  double sigma = 0.0;
  double target = 0.0;  // N on the body
  std::size_t body = 0, front = 0, sides = 0;
  int stage = 0;        // 0 press, 1 hold, 2 drag, 3 done
  bool touched = false;
  double fz = 0.0;      // the body's filtered normal force, N
  double z_half = std::nan("");
  double f_half = 0.0;
  double gain = 0.0;
  double integral = 0.0;
  std::uint64_t hold_left = 0;
  double x0 = 0.0, z0 = 0.0;
  Bins bins;
  double sum_sigma = 0.0, sum_body = 0.0, sum_front = 0.0, sum_sides = 0.0;
  std::uint64_t drag = 0;
  std::uint64_t steps = 0;
  ShearCurve curve;
};

}  // namespace

auto run_shears(const BevameterSettings& s, const SettledBed& bed, const std::vector<ShearSpec>& shears, int threads,
                const BevameterProgress& progress) -> std::vector<ShearCurve> {
  const auto t0 = clock_type::now();
  std::string run = "shear";
  for (const ShearSpec& q : shears) run += fmt::format(" {}", q.normal_stress);
  run += " Pa";
  Engine e = restored_engine(s, bed, threads);
  const SandBedSettings& b = s.bed;
  const double R = b.radius;
  const double surface = sand_surface_height(e.particles(), b);
  const double h = s.grouser_height;
  const double t = s.wall_thickness;
  const double area = (s.shear_length - t) * (s.shear_width - t);  // the body's footprint, inside the outer skins
  const double top = 2.0 * h + 6.0 * R;                             // the lid block's top stays above the sand
  std::vector<Tray> trays(shears.size());
  for (std::size_t i = 0; i < shears.size(); ++i) {
    Tray& q = trays[i];
    q.sigma = shears[i].normal_stress;
    q.target = q.sigma * area;
    ShearTray mesh = make_shear_tray(s, top);
    const Vec3 at{shears[i].x - 0.5 * s.shear_travel, 0.0, surface + R + h};  // the grouser tips 1 R above the sand
    translate(mesh.body, at);
    translate(mesh.front, at);
    translate(mesh.sides, at);
    q.body = e.add_mesh(mesh.body, at, rough_material, true, "shear tray");
    q.front = e.add_mesh(mesh.front, at, steel_material, true, "shear tray front skin");
    q.sides = e.add_mesh(mesh.sides, at, steel_material, true, "shear tray side and rear skins");
    q.bins.lo = 0.0;
    q.bins.h = 0.25 * R;
    q.curve.target_normal_stress_Pa = q.sigma;
    q.curve.x_m = shears[i].x;
  }
  const double dt = rayleigh_step(e.particles(), e.materials(), b.rayleigh_fraction);
  const double filter = std::min(2e-3, 0.1 * s.servo_time);  // s: the force filter's time constant
  const double a = std::min(1.0, dt / filter);
  const auto every = static_cast<std::uint64_t>(std::max(1.0, std::round(s.servo_interval / dt)));
  const double du = static_cast<double>(every) * dt;
  const double t_integral = 4.0 * s.servo_time;
  const double v_max = 2.0 * std::max(s.load_speed, s.shear_speed);
  const auto hold_steps = static_cast<std::uint64_t>(std::ceil(s.hold_time / dt));
  const double z_limit = surface - 0.5 * b.depth;  // the grouser tips must stay in the upper half of the bed
  auto set_motion = [&](const Tray& q, const Vec3& v) {
    e.set_mesh_motion(q.body, v, {});
    e.set_mesh_motion(q.front, v, {});
    e.set_mesh_motion(q.sides, v, {});
  };
  // The PI servo on the body's normal force: v_z = −g (err + ∫err dt / T_i), err = F_target − F̄_z,
  // g = 1 / (k τ_servo), T_i = 4 τ_servo (critically damped for the sand's stiffness k measured
  // while pressing; the integral removes the lag while the sand dilates under the drag).
  auto servo = [&](Tray& q, double vx) {
    const double err = q.target - q.fz;
    const double vz = -q.gain * (err + (q.integral + err * du) / t_integral);
    if (std::abs(vz) < v_max) q.integral += err * du;  // no wind-up while the velocity is limited
    set_motion(q, {vx, 0.0, std::clamp(vz, -v_max, v_max)});
  };
  for (const Tray& q : trays) set_motion(q, {0.0, 0.0, -s.press_speed});
  e.prepare();
  std::uint64_t steps = 0;
  for (std::size_t left = trays.size(); left > 0;) {
    e.step(dt);
    ++steps;
    const bool update = steps % every == 0;
    double least = 1.0;
    for (Tray& q : trays) {
      if (q.stage == 3) continue;
      const WallLoad& lb = e.mesh_load(q.body);
      q.fz += a * (lb.force.z - q.fz);
      const Vec3 at = e.mesh(q.body).point;
      if (q.stage < 2) least = 0.0;
      if (q.stage == 0) {
        // 1. Press: at press_speed to the first touch, then at load_speed until the sand carries
        //    the normal load (no more: the sand is not loaded past the test's stress, and the
        //    grousers go in as far as that load takes them).
        if (!q.touched && q.fz >= 0.05 * q.target) {
          q.touched = true;
          set_motion(q, {0.0, 0.0, -s.load_speed});
        }
        if (std::isnan(q.z_half) && q.fz >= 0.5 * q.target) {
          q.z_half = at.z;
          q.f_half = q.fz;
        }
        if (at.z - h < z_limit)
          raise(errc::no_convergence,
                fmt::format("bevameter shear at {} Pa: the tray's grousers reached half the bed depth without carrying "
                            "the normal load ({:.3g} of {:.3g} N)",
                            q.sigma, q.fz, q.target));
        if (q.fz >= q.target) {
          const double k = std::max(q.fz - q.f_half, 0.05 * q.target) / std::max(q.z_half - at.z, 0.05 * R);
          q.gain = 1.0 / (k * s.servo_time);
          q.stage = 1;
          q.hold_left = hold_steps;
          servo(q, 0.0);
        }
      } else if (q.stage == 1) {
        // 2. Hold under the servo.
        if (q.hold_left > 0) --q.hold_left;
        if (q.hold_left == 0) {
          q.stage = 2;
          q.x0 = at.x;
          q.z0 = at.z;
          q.curve.embedment_m = surface - (at.z - h);
          servo(q, s.shear_speed);
        } else if (update) {
          servo(q, 0.0);
        }
      } else {
        // 3. Drag along +x under the servo.
        const double j = at.x - q.x0;
        const double sigma = lb.force.z / area;
        q.bins.add(j, -lb.force.x / area, sigma, at.z - q.z0);
        q.sum_sigma += sigma;
        q.sum_body += -lb.force.x;
        q.sum_front += -e.mesh_load(q.front).force.x;
        q.sum_sides += -e.mesh_load(q.sides).force.x;
        ++q.drag;
        least = std::min(least, j / s.shear_travel);
        if (j >= s.shear_travel) {
          q.stage = 3;
          q.steps = steps;
          set_motion(q, {});
          --left;
        } else if (update) {
          servo(q, s.shear_speed);
        }
      }
    }
    if (steps % 500 == 0) report(progress, run, "press, hold, drag", least);
  }
  const double d = mean_grain_diameter(b);
  std::vector<ShearCurve> out;
  for (Tray& q : trays) {
    ShearCurve& c = q.curve;
    c.normal_stress_Pa = q.sum_sigma / static_cast<double>(q.drag);
    c.bulldozing_fraction = q.sum_body > 0.0 ? q.sum_front / q.sum_body : std::nan("");
    c.side_fraction = q.sum_body > 0.0 ? q.sum_sides / q.sum_body : std::nan("");
    const Bins& bins = q.bins;
    for (std::size_t k = 0; k < bins.count.size(); ++k) {
      if (bins.count[k] == 0) continue;
      const auto n = static_cast<double>(bins.count[k]);
      c.displacement_m.push_back(bins.centre(k));
      c.shear_stress_Pa.push_back(bins.sum[k] / n);
      c.normal_stress_series_Pa.push_back(bins.sum2[k] / n);
      c.rise_m.push_back(bins.sum3[k] / n);
    }
    // The peak: the largest running mean over 5 bins (1.25 R of displacement), its SE that of a
    // 5-bin mean from the scatter of the bins about the running mean.
    const std::vector<double>& tau = c.shear_stress_Pa;
    const std::size_t nb = tau.size();
    std::vector<double> smooth(nb, 0.0);
    double scatter = 0.0;
    for (std::size_t k = 0; k < nb; ++k) {
      const std::size_t lo = k >= 2 ? k - 2 : 0;
      const std::size_t hi = std::min(nb - 1, k + 2);
      for (std::size_t w = lo; w <= hi; ++w) smooth[k] += tau[w];
      smooth[k] /= static_cast<double>(hi - lo + 1);
      scatter += (tau[k] - smooth[k]) * (tau[k] - smooth[k]);
    }
    std::size_t kp = 0;
    for (std::size_t k = 1; k < nb; ++k)
      if (smooth[k] > smooth[kp]) kp = k;
    if (nb > 0) {
      c.peak_shear_stress_Pa = smooth[kp];
      c.peak_displacement_m = c.displacement_m[kp];
      c.peak_se_Pa = std::sqrt(scatter / static_cast<double>(nb) / 5.0);
    }
    c.inertial_number = s.shear_speed / (10.0 * d) * d * std::sqrt(b.density / std::max(c.normal_stress_Pa, 1e-9));
    c.simulated_s = static_cast<double>(q.steps) * dt;
    c.steps = q.steps;
    c.run_particles = e.size();
    c.wall_seconds = seconds_since(t0);
    out.push_back(std::move(c));
  }
  report(progress, run, "done", 1.0);
  return out;
}

}  // namespace terra::dem
