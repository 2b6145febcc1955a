// terra::dem contact laws: Hertz–Mindlin no-slip with viscous damping from the restitution
// coefficient and constant directional rolling torque (seed §3.1, Eqs. 16–26, the EDEM model).
//
// Each law is a small struct chosen at compile time and composed by Contact<N, T, D, R>
// (LIGGGHTS ContactModel<Style>, MercuryDPM Interaction<Normal, Friction>): no virtual call per
// contact, no state shared between the parts. The order N -> D -> T -> R is part of the contract:
// the tangential law reads the total normal force (its Coulomb cap), the rolling law the elastic
// normal force. The laws only compute forces; geometry, neighbour search and integration live in
// geometry.hpp, neighbor.hpp and integrator.hpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <string_view>

#include "terra/dem/material.hpp"
#include "terra/dem/vec3.hpp"

namespace terra::dem {

/// One contact as the laws see it. Body i is a sphere; body j a sphere or a wall.
struct ContactGeometry {
  Vec3 normal;            ///< unit normal from j to i
  double overlap = 0.0;   ///< δ > 0, m
  double radius_eff = 0;  ///< R*: 1/R* = 1/Ri + 1/Rj (seed Eq. 18; a plane has Rj = ∞)
  double mass_eff = 0.0;  ///< m*: 1/m* = 1/mi + 1/mj (seed Eq. 20; a wall has mj = ∞)
  double arm_i = 0.0;     ///< distance from i's centre to the contact point (seed: R_i of Eq. 26)
  double arm_j = 0.0;     ///< the same for j (0 for a wall)
  Vec3 velocity;          ///< velocity of i relative to j at the contact point
  Vec3 spin_i;            ///< ω_i (the rolling law of seed Eq. 26 reads each body's own)
  Vec3 spin_j;            ///< ω_j (zero for a wall)
};

/// What a rolling law returns: the torque on each body per unit lever arm (N), so that body k
/// gets arm_k × this (seed Eq. 26: τ_k = −μr F_sn R_k ω̂_k).
struct RollingTorque {
  Vec3 i;
  Vec3 j;
};

/// Per-pair state carried from step to step (the contact history).
struct ContactHistory {
  Vec3 tangential_overlap;  ///< δ_τ: the integrated tangential displacement, in the tangent plane
};

/// What a contact does to its two bodies.
struct ContactForce {
  Vec3 force;                   ///< on i, applied at the contact point (j gets −force)
  Vec3 torque_i;                ///< on i, about its centre
  Vec3 torque_j;                ///< on j, about its centre (unused for a wall)
  double normal_force = 0.0;    ///< F_n = F_sn + F_dn, along normal (negative: net tension)
  double normal_elastic = 0.0;  ///< F_sn
};

/// The normal law's answer: elastic force and contact stiffness.
struct NormalElastic {
  double force = 0.0;      ///< F_sn, N
  double stiffness = 0.0;  ///< S_n = dF_sn/dδ, N/m
};

// --- normal --------------------------------------------------------------------------------------

/// Hertz (seed Eq. 16; Johnson 1985 Eq. 4.23): F_sn = (4/3) E* √R* δ^{3/2},
/// S_n = 2 E* √(R* δ) (seed Eq. 22).
struct HertzNormal {
  [[nodiscard]] auto operator()(const ContactGeometry& g, const PairCoefficients& p) const noexcept
      -> NormalElastic {
    const double a = std::sqrt(g.radius_eff * g.overlap);  // Hertz contact radius
    return {4.0 / 3.0 * p.youngs_eff * a * g.overlap, 2.0 * p.youngs_eff * a};
  }
};

// --- damping -------------------------------------------------------------------------------------

/// Viscous damping coefficient of the seed/EDEM form (seed Eqs. 19, 23; Tsuji et al. 1992 scaling):
/// F_d = −γ v_rel with γ = −2 √(5/6) β √(S m*) >= 0 (β <= 0 from seed Eq. 21).
struct ViscousDamping {
  [[nodiscard]] auto operator()(double beta, double stiffness, double mass_eff) const noexcept -> double {
    return -2.0 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(stiffness * mass_eff);
  }
};

/// No damping (elastic contacts whatever the pair's restitution says).
struct NoDamping {
  [[nodiscard]] auto operator()(double, double, double) const noexcept -> double { return 0.0; }
};

// --- tangential ----------------------------------------------------------------------------------

/// Mindlin–Deresiewicz no-slip spring with history and a Coulomb cap (seed Eqs. 24–25, EDEM):
/// F_sτ = −S_τ δ_τ, S_τ = 8 G* √(R* δ), F_dτ = −γ_τ v_τ; |F_τ| <= μs F_n.
/// δ_τ is rotated into the current tangent plane keeping its length (LAMMPS/LIGGGHTS habit), then
/// advanced by v_τ dt. When the cap binds, the spring is truncated so that spring + damping equals
/// the capped force (LAMMPS gran/hertz/history, DEM-Engine): sliding stores no extra elastic energy.
/// The cap uses max(F_n, 0): no friction under net normal tension.
struct MindlinTangential {
  template <class Damping>
  auto operator()(const ContactGeometry& g, const PairCoefficients& p, double normal_force, const Damping& damping,
                  ContactHistory& h, double dt) const noexcept -> Vec3 {
    const Vec3& n = g.normal;
    const Vec3 vt = project_to_plane(g.velocity, n);
    Vec3 xi = h.tangential_overlap;
    // Rotate into the tangent plane keeping the length: remove the normal part ξ·n, then scale by
    // |ξ_before| / |ξ_after| = 1 / √(1 − ε), ε = (ξ·n)² / |ξ|². The normal turns little in a step
    // (ε ~ 1e-10 in a packing), so for ε < 1e-5 the series 1 + ε/2 + 3ε²/8 is used: its error
    // (5ε³/16 < 4e-16) is below rounding, and the hot path saves a square root.
    const double xn = dot(xi, n);
    if (xn != 0.0) {
      const double before2 = norm2(xi);
      xi -= xn * n;
      const double eps = xn * xn / before2;
      if (eps < 1e-5) {
        xi *= 1.0 + eps * (0.5 + 0.375 * eps);
      } else {
        const double after2 = norm2(xi);
        xi = after2 > 0.0 ? std::sqrt(before2 / after2) * xi : Vec3{};
      }
    }
    xi += dt * vt;

    const double kt = 8.0 * p.shear_eff * std::sqrt(g.radius_eff * g.overlap);  // seed Eq. 25
    const double gt = damping(p.beta, kt, g.mass_eff);                          // seed Eq. 23 with S_τ
    Vec3 ft = -kt * xi - gt * vt;
    const double cap = p.friction * std::max(normal_force, 0.0);
    const double f2 = norm2(ft);
    if (f2 > cap * cap) {  // |F_τ| > cap, compared in squares: no sqrt while the contact sticks
      const double f = std::sqrt(f2);
      ft = f > 0.0 ? (cap / f) * ft : Vec3{};
      xi = (-1.0 / kt) * (ft + gt * vt);  // truncated spring
    }
    h.tangential_overlap = xi;
    return ft;
  }
};

/// LIGGGHTS 3.8's tangential history model (tangential_model_history.h), for the cross-check with
/// a LIGGGHTS run (`--tangential-cap liggghts`): δ_τ is advanced by v_τ dt and then projected onto
/// the tangent plane (its length not kept); the spring alone, S_τ |δ_τ|, is compared with
/// μs |F_n| (the absolute value: friction under net normal tension too); while it slides the
/// force is the capped spring without damping, and δ_τ is truncated to it; while it sticks, the
/// spring plus the damping −γ_τ v_τ (so the force may exceed μs |F_n| by the damping).
struct LiggghtsTangential {
  template <class Damping>
  auto operator()(const ContactGeometry& g, const PairCoefficients& p, double normal_force, const Damping& damping,
                  ContactHistory& h, double dt) const noexcept -> Vec3 {
    const Vec3& n = g.normal;
    const Vec3 vt = project_to_plane(g.velocity, n);
    Vec3 xi = h.tangential_overlap + dt * vt;
    xi -= dot(xi, n) * n;
    const double kt = 8.0 * p.shear_eff * std::sqrt(g.radius_eff * g.overlap);
    Vec3 ft = -kt * xi;
    const double spring = kt * std::sqrt(norm2(xi));
    const double cap = p.friction * std::abs(normal_force);
    if (spring > cap) {
      ft = spring > 0.0 ? (cap / spring) * ft : Vec3{};
      xi = (-1.0 / kt) * ft;
    } else {
      ft -= damping(p.beta, kt, g.mass_eff) * vt;
    }
    h.tangential_overlap = xi;
    return ft;
  }
};

/// Frictionless contacts.
struct NoTangential {
  template <class Damping>
  auto operator()(const ContactGeometry&, const PairCoefficients&, double, const Damping&, ContactHistory&,
                  double) const noexcept -> Vec3 {
    return {};
  }
};

// --- rolling -------------------------------------------------------------------------------------

/// Constant directional torque, the seed's Eq. 26 (EDEM's standard rolling friction, Ai et al.
/// 2011 model A as EDEM writes it): each body k gets τ_k = −μr F_sn R_k ω̂_k, ω̂_k the unit
/// vector of its *own* angular velocity; zero for a body with |ω_k| <= omega_min (no direction at
/// rest). The two torques are not equal and opposite: like EDEM's, this law does not conserve
/// angular momentum (tests/dem: a free cluster conserves it only with μr = 0).
struct ConstantTorqueRolling {
  double omega_min = 1e-12;  ///< rad/s
  [[nodiscard]] auto operator()(const ContactGeometry& g, const PairCoefficients& p, double normal_elastic) const
      noexcept -> RollingTorque {
    if (p.rolling_friction == 0.0) return {};
    const double m = -p.rolling_friction * normal_elastic;
    auto along = [&](const Vec3& w) -> Vec3 {
      const double w2 = norm2(w);
      return w2 > omega_min * omega_min ? (m / std::sqrt(w2)) * w : Vec3{};
    };
    return {along(g.spin_i), along(g.spin_j)};
  }
};

/// LIGGGHTS' `rolling_friction cdt` as LIGGGHTS 3.8 computes it (rolling_model_cdt.h): with the
/// relative spin w = ω_i − ω_j, t = μr F_n R* ŵ, R* = R_i R_j / (R_i + R_j) between spheres and R_i
/// on a wall (ContactGeometry::radius_eff), F_n the elastic normal force; without torsion
/// (LIGGGHTS' default, `torsionTorque off`) t's component along the normal is removed after the
/// direction is taken, so its magnitude is μr F_n R* |w_t| / |w|. Body i gets −t, body j +t:
/// angular momentum is conserved, and spheres turning together are not braked. Between equal
/// spheres R* = R/2: half Eq. 26's torque. (Returned per unit lever arm, as every rolling law.)
struct CdtRolling {
  bool torsion = false;  ///< LIGGGHTS' torsionTorque
  [[nodiscard]] auto operator()(const ContactGeometry& g, const PairCoefficients& p, double normal_elastic) const
      noexcept -> RollingTorque {
    if (p.rolling_friction == 0.0) return {};
    const Vec3 w = g.spin_i - g.spin_j;
    const double wm = std::sqrt(norm2(w));
    if (!(wm > 0.0)) return {};
    Vec3 t = (p.rolling_friction * normal_elastic * g.radius_eff / wm) * w;
    if (!torsion) t = t - dot(t, g.normal) * g.normal;
    return {(-1.0 / g.arm_i) * t, g.arm_j > 0.0 ? (1.0 / g.arm_j) * t : Vec3{}};
  }
};

/// The rolling law of a run (`--rolling-law`): the paper's Eq. 26 (ConstantTorqueRolling, EDEM's
/// standard rolling friction) or LIGGGHTS' `rolling_friction cdt` (CdtRolling).
enum class RollingLaw : unsigned char { eq26, cdt };
/// The tangential cap of a run (`--tangential-cap`): total (MindlinTangential: spring plus damping
/// capped at μs max(F_n, 0)) or liggghts (LiggghtsTangential: the spring capped at μs |F_n|, no
/// damping while sliding).
enum class TangentialCap : unsigned char { total, liggghts };

[[nodiscard]] constexpr auto rolling_law_name(RollingLaw law) noexcept -> const char* {
  return law == RollingLaw::cdt ? "cdt" : "eq26";
}
[[nodiscard]] constexpr auto tangential_cap_name(TangentialCap cap) noexcept -> const char* {
  return cap == TangentialCap::liggghts ? "liggghts" : "total";
}

/// The contact law's choices of a run: the rolling law, cdt's torsion flag (LIGGGHTS'
/// torsionTorque; cdt only) and the tangential cap. The defaults are the paper's model.
struct ContactChoice {
  RollingLaw rolling = RollingLaw::eq26;
  bool torsion = false;
  TangentialCap tangential = TangentialCap::total;
  [[nodiscard]] constexpr auto is_default() const noexcept -> bool {
    return rolling == RollingLaw::eq26 && !torsion && tangential == TangentialCap::total;
  }
};

/// The part of a store key (beds, points, heaps) that names the choices: "" for the defaults, so
/// that the keys of runs stored before the law could be chosen keep their meaning, else e.g.
/// "; rolling cdt torsion; tangential liggghts" (each part only where it is not the default).
[[nodiscard]] auto contact_key(const ContactChoice& c) -> std::string;
/// Throws terra::error(bad_input) naming rolling_torsion when the flag is set for Eq. 26 (cdt only).
void check_contact(const ContactChoice& c);
/// Parse "eq26" or "cdt"; throws terra::error(bad_input) naming `field` for anything else.
[[nodiscard]] auto parse_rolling_law(std::string_view text, std::string_view field) -> RollingLaw;
/// Parse "total" or "liggghts"; throws terra::error(bad_input) naming `field` for anything else.
[[nodiscard]] auto parse_tangential_cap(std::string_view text, std::string_view field) -> TangentialCap;

/// The terra.meta keys of a run's contact choices: rolling_law, rolling_torsion, tangential_cap (also
/// the calibration store's). read_contact_meta reads them back (bad_input naming the key and the
/// file for a bad value); a deck exported before they were written ran cdt with torsion on.
auto contact_meta(const ContactChoice& c) -> std::map<std::string, std::string>;
auto read_contact_meta(const std::map<std::string, std::string>& meta, const std::string& file) -> ContactChoice;

/// The rolling law chosen per run: Eq. 26 or cdt (with its torsion flag); with law = eq26 it is
/// ConstantTorqueRolling bit for bit. A law to call directly: the engine does not branch per
/// contact, it runs the concrete law the choice stands for (with_concrete_law, below).
struct ChosenRolling {
  RollingLaw law = RollingLaw::eq26;
  ConstantTorqueRolling eq26{};
  CdtRolling cdt{};
  [[nodiscard]] auto operator()(const ContactGeometry& g, const PairCoefficients& p, double normal_elastic) const
      noexcept -> RollingTorque {
    return law == RollingLaw::cdt ? cdt(g, p, normal_elastic) : eq26(g, p, normal_elastic);
  }
};

/// The tangential law chosen per run, as ChosenRolling: MindlinTangential (total) bit for bit by
/// default, or LiggghtsTangential.
struct ChosenTangential {
  TangentialCap cap = TangentialCap::total;
  template <class Damping>
  auto operator()(const ContactGeometry& g, const PairCoefficients& p, double normal_force, const Damping& damping,
                  ContactHistory& h, double dt) const noexcept -> Vec3 {
    return cap == TangentialCap::liggghts ? LiggghtsTangential{}(g, p, normal_force, damping, h, dt)
                                          : MindlinTangential{}(g, p, normal_force, damping, h, dt);
  }
};

/// No rolling resistance.
struct NoRolling {
  [[nodiscard]] auto operator()(const ContactGeometry&, const PairCoefficients&, double) const noexcept
      -> RollingTorque {
    return {};
  }
};

// --- composition ---------------------------------------------------------------------------------

/// One contact law from one sub-law per slot, composed at compile time.
template <class Normal, class Tangential, class Damping, class Rolling>
struct Contact {
  Normal normal{};
  Tangential tangential{};
  Damping damping{};
  Rolling rolling{};

  /// Forces and torques of one contact with overlap > 0; updates its history in place.
  auto operator()(const ContactGeometry& g, const PairCoefficients& p, ContactHistory& h, double dt) const noexcept
      -> ContactForce {
    // Normal: elastic (Eq. 16) plus damping (Eq. 19) on the normal relative velocity.
    const NormalElastic ne = normal(g, p);
    const double vn = dot(g.velocity, g.normal);
    const double fn = ne.force - damping(p.beta, ne.stiffness, g.mass_eff) * vn;
    // Tangential (Eqs. 23–25), capped by μs F_n.
    const Vec3 ft = tangential(g, p, fn, damping, h, dt);
    // Rolling (Eq. 26), from the elastic normal force.
    const RollingTorque tr = rolling(g, p, ne.force);

    ContactForce c;
    c.force = fn * g.normal + ft;
    const Vec3 nxf = cross(g.normal, ft);  // the contact point is at −arm_i n from i, +arm_j n from j
    c.torque_i = g.arm_i * (tr.i - nxf);
    c.torque_j = g.arm_j * (tr.j - nxf);
    c.normal_force = fn;
    c.normal_elastic = ne.force;
    return c;
  }
};

/// The seed's model: EDEM Hertz–Mindlin (no-slip) with constant directional rolling friction.
using HertzMindlin = Contact<HertzNormal, MindlinTangential, ViscousDamping, ConstantTorqueRolling>;
/// The same with LIGGGHTS' `rolling_friction cdt` exactly (CdtRolling): the law of a LIGGGHTS run;
/// it conserves angular momentum, as the paper's per-body form does not.
using HertzMindlinCdt = Contact<HertzNormal, MindlinTangential, ViscousDamping, CdtRolling>;
/// Hertz–Mindlin with the rolling law and the tangential cap chosen per run (ChosenRolling,
/// ChosenTangential): the law of terra's DEM experiments (Engine); chosen_contact makes it.
using HertzMindlinChosen = Contact<HertzNormal, ChosenTangential, ViscousDamping, ChosenRolling>;
[[nodiscard]] constexpr auto chosen_contact(const ContactChoice& choice) noexcept -> HertzMindlinChosen {
  HertzMindlinChosen c;
  c.tangential.cap = choice.tangential;
  c.rolling.law = choice.rolling;
  c.rolling.cdt.torsion = choice.torsion;
  return c;
}
/// Call f with the concrete law that a chosen one stands for (HertzMindlin, HertzMindlinCdt, and
/// both with LiggghtsTangential): the engine's force pass is compiled for each, so the choice costs
/// one branch per pass, none per contact. Any other law is passed as it is.
template <class Law, class F>
decltype(auto) with_concrete_law(const Law& law, F&& f) {
  return f(law);
}
template <class F>
decltype(auto) with_concrete_law(const HertzMindlinChosen& c, F&& f) {
  const bool cdt = c.rolling.law == RollingLaw::cdt;
  if (c.tangential.cap == TangentialCap::liggghts) {
    if (cdt) return f(Contact<HertzNormal, LiggghtsTangential, ViscousDamping, CdtRolling>{.rolling = c.rolling.cdt});
    return f(Contact<HertzNormal, LiggghtsTangential, ViscousDamping, ConstantTorqueRolling>{.rolling = c.rolling.eq26});
  }
  if (cdt) return f(HertzMindlinCdt{.rolling = c.rolling.cdt});
  return f(HertzMindlin{.rolling = c.rolling.eq26});
}

/// Frictionless, undamped Hertz spheres (an elastic check of the integration).
using HertzElastic = Contact<HertzNormal, NoTangential, NoDamping, NoRolling>;

}  // namespace terra::dem
