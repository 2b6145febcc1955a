// terra::dem::collide — one binary collision, sphere on sphere or sphere on a rigid plane, with
// the paper's contact law (Chung & Ooi 2011 Tests 1–4; `terra dem collide`).
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "terra/dem/contact.hpp"
#include "terra/dem/fields.hpp"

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
  ContactChoice contact;  ///< the contact law's choices (contact.hpp: --rolling-law, --rolling-torsion, --tangential-cap)
};
/// The collision's numbers and their own rules (fields.hpp); validate() adds the steps per contact.
template <>
struct SettingTable<CollisionSetup> {
  using S = CollisionSetup;
  static constexpr std::array rows{
      Setting<S>{"radius", &S::radius, rule::above(0.0, "must be > 0 (m)")},
      Setting<S>{"youngs_modulus", &S::youngs_modulus, rule::above(0.0, "must be > 0 (Pa)")},
      Setting<S>{"poisson", &S::poisson, rule::range(-1.0, true, 0.5, true, "must satisfy -1 < nu < 0.5")},
      Setting<S>{"density", &S::density, rule::above(0.0, "must be > 0 (kg/m^3)")},
      Setting<S>{"speed", &S::speed, rule::above(0.0, "must be > 0 (m/s)")},
      Setting<S>{"angle_deg", &S::angle_deg, rule::range(0.0, false, 90.0, true, "must satisfy 0 <= angle < 90 (degrees from the normal)")},
      Setting<S>{"restitution", &S::restitution, rule::range(0.0, true, 1.0, false, "must satisfy 0 < e <= 1")},
      Setting<S>{"friction", &S::friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"rolling_friction", &S::rolling_friction, rule::at_least(0.0, "must be >= 0")},
      Setting<S>{"spin", &S::spin, rule::finite("must be finite (rad/s)")},
  };
};

/// Check every field; throws terra::error(bad_input) naming the first bad one.
void validate(const CollisionSetup& s);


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

/// The reports of `terra dem collide`: one JSON object (setup and result, with the Hertz values),
/// and the table beside Hertz theory.
auto collision_json(const CollisionSetup& s, const CollisionResult& r) -> std::string;
auto collision_text(const CollisionSetup& s, const CollisionResult& r) -> std::string;

}  // namespace terra::dem
