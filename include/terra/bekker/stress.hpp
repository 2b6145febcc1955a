// Pressure–sinkage (Bekker, Reece) and Janosi–Hanamoto shear (MODEL.md §2–3), as pure functions.
#pragma once

#include <cmath>

#include "terra/core/params.hpp"
#include "terra/core/scalar.hpp"

namespace terra::bekker {

/// The pressure law written as p(z) = k_p z^n for a wheel of width b:
/// Bekker k_p = k_c / b + k_phi (Bekker 1956); Reece k_p = (c k'_c + rho g b k'_phi) / b^n (Reece 1965).
template <class T>
auto pressure_coefficient(const Soil<T>& s, const T& n, const T& width) -> T {
  using std::exp;
  using std::log;
  if (s.pressure_law == PressureLaw::reece) {
    const T gamma = s.density * standard_gravity;
    const T k = s.cohesion * s.k_c_prime + gamma * width * s.k_phi_prime;
    return k * exp(-n * log(width));
  }
  return s.k_c / width + s.k_phi;
}

/// p(z) = k_p z^n for z > 0, and 0 otherwise (explicit branch: no log(0) in a derivative).
template <class T, class S>
auto pressure(const T& z, const S& k_p, const S& n) -> T {
  using std::exp;
  using std::log;
  if (!(z > 0.0)) {
    return T(0.0);
  }
  return k_p * exp(n * log(z));
}

/// Janosi–Hanamoto shear stress in its sign form: tau = sign(j) (c + sigma tan phi) (1 − exp(−|j|/K));
/// `full`: |j| is infinite (the rim-turn timing at a locked wheel), tau = sign(j) (c + sigma tan phi).
template <class T, class S>
auto janosi_shear(const T& sigma, const T& j, const S& cohesion, const S& tan_phi, const S& inv_K, bool full = false)
    -> T {
  using std::exp;
  const T aj = (j < 0.0) ? T(-j) : j;
  const T tau = full ? T(cohesion + sigma * tan_phi) : T((cohesion + sigma * tan_phi) * (1.0 - exp(-aj * inv_K)));
  return (j < 0.0) ? T(-tau) : tau;
}

}  // namespace terra::bekker
