// One binary collision with the seed's contact law: set up, step until separation, measure.
#include "terra/dem/collision.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "terra/dem/integrator.hpp"
#include "terra/dem/engine.hpp"
#include "common/json.hpp"
#include "contact_json.hpp"
#include "terra/core/error.hpp"

namespace terra::dem {

void validate(const CollisionSetup& s) {
  check_rows(s);
  if (!(s.steps_per_contact >= 10 && s.steps_per_contact <= 100000))
    raise_field("steps_per_contact", fmt::format("{}", s.steps_per_contact), "must satisfy 10 <= steps <= 100000");
  check_contact(s.contact);
}

auto collide(const CollisionSetup& s) -> CollisionResult {
  validate(s);

  MaterialTable mt;
  const MaterialId ball = mt.add({s.youngs_modulus, s.poisson, s.density});
  const MaterialId wall = mt.add(Material::rigid());
  const PairProperties pp{s.restitution, s.friction, s.rolling_friction};
  mt.set_pair(ball, ball, pp);
  mt.set_pair(ball, wall, pp);
  const PairCoefficients pc = mt.pair(ball, s.plane ? wall : ball);

  const double th = s.angle_deg * std::numbers::pi / 180.0;
  const double vn = s.speed * std::cos(th);
  const double vt = s.speed * std::sin(th);
  const Vec3 dir{std::sin(th), 0.0, -std::cos(th)};  // the first sphere moves along dir, towards −z

  // The engine with two spheres (or one and the plane z = 0): no gravity, a box around them.
  EngineSettings es;
  const double extent = 20.0 * s.radius;
  es.box = {{-extent, -extent, -extent}, {extent, extent, extent}, false, false};
  es.skin = 0.1 * s.radius;
  Engine sys(mt, es, chosen_contact(s.contact));
  if (s.plane) {
    sys.add_sphere(1, {0.0, 0.0, s.radius}, s.radius, ball, s.speed * dir, {0.0, s.spin, 0.0});
    sys.add_plane({}, {0.0, 0.0, 1.0}, wall);
  } else {
    sys.add_sphere(1, {0.0, 0.0, s.radius}, s.radius, ball, 0.5 * s.speed * dir, {0.0, s.spin, 0.0});
    sys.add_sphere(2, {0.0, 0.0, -s.radius}, s.radius, ball, -0.5 * s.speed * dir, {0.0, s.spin, 0.0});
  }
  sys.prepare();
  const ParticleStore& p = sys.particles();
  const auto first = [&] { return sys.index_of(1); };
  const auto second = [&] { return sys.index_of(2); };
  const double m_eff = s.plane ? p.mass[first()] : 0.5 * p.mass[first()];
  const double r_eff = s.plane ? s.radius : 0.5 * s.radius;

  CollisionResult r;
  r.hertz_max_overlap = hertz_max_overlap(m_eff, r_eff, pc.youngs_eff, vn);
  r.hertz_max_force = hertz_max_force(m_eff, r_eff, pc.youngs_eff, vn);
  r.hertz_contact_time = hertz_contact_time(m_eff, r_eff, pc.youngs_eff, vn);
  const double dt = r.hertz_contact_time / s.steps_per_contact;
  r.time_step = dt;

  // The bodies touch at t = 0 (δ = 0): contact starts exactly then. The overlap from the
  // positions, the normal force from the contact force on the first sphere (no gravity).
  const std::size_t max_steps = 1000 * static_cast<std::size_t>(s.steps_per_contact);
  double last_overlap = 0.0;
  bool touched = false;
  bool separated = false;
  for (std::size_t k = 1; k <= max_steps; ++k) {
    sys.step(dt);
    const Vec3 d = s.plane ? p.position[first()] : p.position[first()] - p.position[second()];
    const double gap = s.plane ? d.z - s.radius : norm(d) - 2.0 * s.radius;  // −δ
    if (gap < 0.0) {
      touched = true;
      const Vec3 n = s.plane ? Vec3{0.0, 0.0, 1.0} : (1.0 / norm(d)) * d;
      r.max_overlap = std::max(r.max_overlap, -gap);
      r.max_force = std::max(r.max_force, dot(p.force[first()], n));
      last_overlap = -gap;
    } else if (touched) {
      // δ crossed zero during this step: interpolate linearly on the overlap
      r.contact_time = (static_cast<double>(k) - 1.0 + last_overlap / (last_overlap + gap)) * dt;
      r.steps = k;
      separated = true;
      break;
    }
  }
  if (!separated)
    raise(errc::no_convergence, fmt::format("dem collide: the bodies did not separate within {} steps", max_steps));

  const Vec3 vrel = s.plane ? p.velocity[first()] : p.velocity[first()] - p.velocity[second()];
  r.restitution = vrel.z / vn;
  r.tangential_restitution = vt > 0.0 ? vrel.x / vt : std::numeric_limits<double>::quiet_NaN();
  r.spin_out = p.angular_velocity[first()].y;
  r.tangential_velocity_out = p.velocity[first()].x;
  return r;
}

auto collision_json(const CollisionSetup& s, const CollisionResult& r) -> std::string {
  json::Value j;
  j["geometry"] = s.plane ? "sphere-plane" : "sphere-sphere";
  j["radius_m"] = s.radius;
  j["youngs_modulus_Pa"] = s.youngs_modulus;
  j["poisson"] = s.poisson;
  j["density_kg_m3"] = s.density;
  j["speed_m_s"] = s.speed;
  j["angle_deg"] = s.angle_deg;
  j["restitution_in"] = s.restitution;
  j["friction"] = s.friction;
  j["rolling_friction"] = s.rolling_friction;
  add_contact_json(j, s.contact);
  j["spin_in_rad_s"] = s.spin;
  j["max_overlap_m"] = r.max_overlap;
  j["max_force_N"] = r.max_force;
  j["contact_time_s"] = r.contact_time;
  j["restitution_out"] = r.restitution;
  j["tangential_restitution"] = r.tangential_restitution;
  j["spin_out_rad_s"] = r.spin_out;
  j["tangential_velocity_out_m_s"] = r.tangential_velocity_out;
  j["time_step_s"] = r.time_step;
  j["steps"] = r.steps;
  j["hertz_max_overlap_m"] = r.hertz_max_overlap;
  j["hertz_max_force_N"] = r.hertz_max_force;
  j["hertz_contact_time_s"] = r.hertz_contact_time;
  return json::dump(j, json::Digits::g10);
}

auto collision_text(const CollisionSetup& s, const CollisionResult& r) -> std::string {
  std::string out;
  out += fmt::format("# dem collide: {}, R {} m, E {} Pa, nu {}, rho {} kg/m^3, V {} m/s at {} deg; e {}, mu {}, mu_r {}\n",
             s.plane ? "sphere on rigid plane" : "two spheres", s.radius, s.youngs_modulus, s.poisson, s.density,
             s.speed, s.angle_deg, s.restitution, s.friction, s.rolling_friction);
  out += fmt::format("{:<24} {:>14} {:>14}\n", "", "DEM", "Hertz (elastic)");
  out += fmt::format("{:<24} {:>14.6g} {:>14.6g}\n", "max overlap [um]", r.max_overlap * 1e6, r.hertz_max_overlap * 1e6);
  out += fmt::format("{:<24} {:>14.6g} {:>14.6g}\n", "max normal force [N]", r.max_force, r.hertz_max_force);
  out += fmt::format("{:<24} {:>14.6g} {:>14.6g}\n", "contact time [us]", r.contact_time * 1e6, r.hertz_contact_time * 1e6);
  out += fmt::format("{:<24} {:>14.6g}\n", "restitution out", r.restitution);
  if (std::isfinite(r.tangential_restitution))
    out += fmt::format("{:<24} {:>14.6g}\n", "tangential restitution", r.tangential_restitution);
  out += fmt::format("{:<24} {:>14.6g}\n", "spin out [rad/s]", r.spin_out);
  out += fmt::format("{:<24} {:>14.6g}\n", "tangential v out [m/s]", r.tangential_velocity_out);
  out += fmt::format("{:<24} {:>14.6g}  ({} steps, dt = t_c/{})\n", "time step [s]", r.time_step, r.steps,
             s.steps_per_contact);
  return out;
}

}  // namespace terra::dem
