// terra::dem time integration: velocity Verlet for translation and rotation of spheres
// (Swope et al. 1982; the LAMMPS fix nve/sphere form), and the time-step rules.
//
//   v += (dt/2) F/m, ω += (dt/2) T/I;  x += dt v;  forces at x(t+dt) with v(t+dt/2), ω(t+dt/2);
//   v += (dt/2) F/m, ω += (dt/2) T/I.
// The contact history is advanced by v_τ(t+dt/2) dt inside the force pass, which is the midpoint
// rule for the tangential displacement over the step.
#pragma once

#include "terra/dem/particle.hpp"

namespace terra::dem {

/// v += h F/m and ω += h T/I for every sphere (h = dt/2 in velocity Verlet).
void kick(ParticleStore& s, double h) noexcept;
/// x += dt v for every sphere (spheres carry no orientation).
void drift(ParticleStore& s, double dt) noexcept;

/// Hertz elastic impact (Johnson 1985 §11.4; the oracle formulas of Chung & Ooi 2011) at relative
/// normal speed v: maximum overlap (15 m* v² / (16 E* √R*))^{2/5}.
auto hertz_max_overlap(double mass_eff, double radius_eff, double youngs_eff, double v) -> double;
/// Maximum force (4/3) E* √R* δmax^{3/2}.
auto hertz_max_force(double mass_eff, double radius_eff, double youngs_eff, double v) -> double;
/// Contact duration t_c = 2.868 (m*² / (R* E*² v))^{1/5}.
auto hertz_contact_time(double mass_eff, double radius_eff, double youngs_eff, double v) -> double;

/// Rayleigh time (Ning & Thornton; EDEM): t_R = π R √(ρ/G) / (0.1631 ν + 0.8766), G = E/(2(1+ν)).
auto rayleigh_time(double radius, double density, double youngs_modulus, double poisson) -> double;

/// Time-step rules. Collisions: dt = t_c / steps_per_contact, t_c the Hertz contact time at the
/// impact speed (50 steps: Chung & Ooi Tests 1, 2, 4 within 0.2 %; restitution within 1.5 % for
/// e >= 0.2, the error first order in dt). Lasting contacts (resting, rolling, packings):
/// dt = rayleigh_fraction · t_R (EDEM's usual 20 %; the rolling tests are within 0.02 % at it).
inline constexpr int steps_per_contact = 50;
inline constexpr double rayleigh_fraction = 0.2;

}  // namespace terra::dem
