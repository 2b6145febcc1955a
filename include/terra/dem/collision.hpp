// terra::dem::collide — one binary collision, sphere on sphere or sphere on a rigid plane, with
// the seed's contact law (Chung & Ooi 2011 Tests 1–4; `terra dem collide`).
#pragma once

#include <cstddef>

namespace terra::dem {

struct CollisionSetup {
  double radius = 0.0;          ///< R, m (both spheres)
  double youngs_modulus = 0.0;  ///< E, Pa
  double poisson = 0.0;         ///< ν
  double density = 0.0;         ///< ρ, kg/m³
  double speed = 0.0;           ///< relative impact speed V, m/s (two spheres: ±V/2 each)
  bool plane = false;           ///< one sphere onto a rigid plane instead of two spheres
  double angle_deg = 0.0;       ///< incidence angle from the normal, degrees
  double restitution = 1.0;     ///< e of the pair
  double friction = 0.0;        ///< μs of the pair
  double rolling_friction = 0.0;  ///< μr of the pair
  double spin = 0.0;            ///< initial ω_y of each sphere (y normal to the plane of incidence), rad/s;
                                ///< two spheres: both spin alike, so the contact slips at 2 R spin
                                ///< (Chung & Ooi Test 7)
  int steps_per_contact = 50;   ///< dt = t_c / steps_per_contact, t_c the Hertz time at V cos θ
};

struct CollisionResult {
  double max_overlap = 0.0;   ///< m
  double max_force = 0.0;     ///< maximum normal contact force (elastic + damping), N
  double contact_time = 0.0;  ///< s (the end interpolated between the last two steps)
  double restitution = 0.0;   ///< −(relative normal velocity out) / (in)
  double tangential_restitution = 0.0;  ///< (relative tangential centre velocity out) / (in); NaN at θ = 0
  double spin_out = 0.0;      ///< ω_y of the (first) sphere after impact, rad/s
  double tangential_velocity_out = 0.0;  ///< v_x of the (first) sphere after impact, m/s
  double time_step = 0.0;     ///< s
  std::size_t steps = 0;
  double hertz_max_overlap = 0.0;   ///< elastic Hertz theory at the normal speed
  double hertz_max_force = 0.0;
  double hertz_contact_time = 0.0;
};

/// Run the collision until the bodies separate. Throws terra::error(bad_input) for bad material
/// or pair values, errc::no_convergence when the bodies have not separated after 1000 t_c.
auto collide(const CollisionSetup& s) -> CollisionResult;

}  // namespace terra::dem
