// The reference path: the same model (models/MODEL.md §1–7) by adaptive quadrature (GSL QAGS) and
// a Brent root solve. Slow; it exists to check the fast path (tests, benchmark). Link terra::reference.
//
// What is its own and what it shares with the fast path (include/terra/bekker/):
//  - its own: the stresses σ, τ and the four integrals W, H, R, T (MODEL.md §2–4, §7's n(i),
//    θm, θ2 and radius effects), written straight from the equations with no change of variable
//    and no splitting (`resultants`), and the θ1 solve (a 64-interval scan for the first
//    crossing, then Brent: `solve`);
//  - shared: the parameter structs (terra/core/params.hpp, incl. Wheel::equivalent_radius's
//    r0 + k b_L), the result types (bekker::Resultants, WheelState), and the step from the four
//    integrals at θ1 to a wheel state: `state_at` calls bekker::at_slip and bekker::assemble
//    (θm, θ2, z0 = r (1 − cos θ1), the bulldozing R_b = k_b b z0² added to R, DP = H − R,
//    DP/W, η). The fast-vs-reference tests therefore do not check that step; tests/unit/
//    test_reference.cpp checks it against the equations written out in the test, and the
//    independent cases of tests/reference/ check the whole chain.
#pragma once

#include "terra/bekker/wheel.hpp"
#include "terra/core/params.hpp"
#include "terra/core/slip.hpp"

namespace terra::reference {

struct Options {
  double epsrel = 1e-12;  ///< QAGS relative tolerance per integral
  double epsabs = 0.0;    ///< QAGS absolute tolerance per integral (in the integrand's units × rad)
  double xtol = 1e-14;    ///< Brent: relative tolerance on theta1
};

/// W, H, R (compaction), T at entry angle theta1 and slip (terra's i, or a Slip in either convention).
auto resultants(const Model<double>& m, double theta1, double slip, const Options& o = {})
    -> bekker::Resultants<double>;
auto resultants(const Model<double>& m, double theta1, const Slip& slip, const Options& o = {})
    -> bekker::Resultants<double>;

/// The wheel state at theta1 (no solve).
auto state_at(const Model<double>& m, double theta1, double slip, double load, const Options& o = {})
    -> WheelState<double>;
auto state_at(const Model<double>& m, double theta1, const Slip& slip, double load, const Options& o = {})
    -> WheelState<double>;

/// theta1 for the load by Brent's method on (0, pi/2]; throws terra::error(wheel_buried).
auto solve(const Model<double>& m, double load, double slip, const Options& o = {}) -> WheelState<double>;
auto solve(const Model<double>& m, double load, const Slip& slip, const Options& o = {}) -> WheelState<double>;

}  // namespace terra::reference
