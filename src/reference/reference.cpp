// Reference path on GSL: QAGS for the four integrals, Brent for theta1 (MODEL.md §4, §6).
#include "terra/reference.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "terra/core/error.hpp"
#include "terra/core/scalar.hpp"

namespace terra::reference {
namespace {

// The stresses and integrals written from MODEL.md §2–4, nothing shared with the fast path but the
// parameter structs (state_at below shares the fast path's at_slip and assemble: reference.hpp).
struct Point {
  const Model<double>* m;
  double theta1, theta_m, theta2, r, b, n, tan_phi, cohesion, rate, K;
  Slip slip;

  [[nodiscard]] double pressure(double z) const {  // MODEL.md §2
    if (!(z > 0.0)) return 0.0;
    const Soil<double>& s = m->soil;
    if (s.pressure_law == PressureLaw::reece) {
      return rate * (s.cohesion * s.k_c_prime + s.density * standard_gravity * b * s.k_phi_prime) * std::pow(z / b, n);
    }
    return rate * (s.k_c / b + s.k_phi) * std::pow(z, n);
  }
  [[nodiscard]] double sigma(double t) const {
    if (t >= theta_m) return pressure(r * (std::cos(t) - std::cos(theta1)));
    const double arg = theta1 - (t - theta2) * (theta1 - theta_m) / (theta_m - theta2);
    return pressure(r * (std::cos(arg) - std::cos(theta1)));
  }
  [[nodiscard]] double tau(double t) const {  // MODEL.md §3
    const double travel = std::sin(theta1) - std::sin(t);
    const double strength = cohesion + sigma(t) * tan_phi;
    double j = 0.0;
    if (slip.s >= 0.0) {  // driving: v / (omega r) = 1 - i = 1 - s
      j = r * ((theta1 - t) - (1.0 - slip.s) * travel);
    } else if (m->contact.braked_shear == BrakedShear::wong) {  // timed by the travel: omega r / v = 1 + s
      j = r * ((1.0 + slip.s) * (theta1 - t) - travel);
    } else if (slip.locked()) {  // timed by the rim's turn, which never comes: fully mobilised backwards
      return travel > 0.0 ? -strength : 0.0;
    } else {  // timed by the rim's turn: v / (omega r) = 1 / (1 + s)
      j = r * ((theta1 - t) - travel / (1.0 + slip.s));
    }
    const double mag = strength * (1.0 - std::exp(-std::abs(j) / K));
    return j < 0.0 ? -mag : mag;
  }
};

struct Integrand {
  const Point* p;
  int which;  // 0 W, 1 H, 2 R, 3 T
};

double integrand(double t, void* data) {
  const auto* d = static_cast<const Integrand*>(data);
  const Point& p = *d->p;
  switch (d->which) {
    case 0: return p.sigma(t) * std::cos(t) + p.tau(t) * std::sin(t);
    case 1: return p.tau(t) * std::cos(t);
    case 2: return p.sigma(t) * std::sin(t);
    default: return p.tau(t);
  }
}

struct Workspace {
  gsl_integration_workspace* w = gsl_integration_workspace_alloc(2000);
  Workspace() = default;
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;
  ~Workspace() { gsl_integration_workspace_free(w); }
};

double integrate(const Point& p, int which, double lo, double hi, double epsabs, const Options& o, Workspace& ws) {
  if (!(hi > lo)) return 0.0;
  Integrand d{&p, which};
  gsl_function f{&integrand, &d};
  double result = 0.0;
  double err = 0.0;
  const int st = gsl_integration_qags(&f, lo, hi, epsabs, o.epsrel, 2000, ws.w, &result, &err);
  if (st != GSL_SUCCESS && st != GSL_EROUND) {
    raise(errc::no_convergence, std::string("reference QAGS failed: ") + gsl_strerror(st));
  }
  return result;
}

Point make_point(const Model<double>& m, double theta1, const Slip& slip) {
  Point p{};
  p.m = &m;
  p.slip = slip;
  p.theta1 = theta1;
  const Effects<double>& e = m.effects;
  // MODEL.md §1, §7: the rules in terra's i lose their slip term at the lock (where it must be 0)
  const double i = slip.locked() ? 0.0 : slip.i;
  const double i_s = slip.s < 0.0 ? -slip.s : 0.0;
  p.theta_m = (m.contact.a + (m.contact.b + e.stress_peak_shift) * i) * theta1;
  p.theta2 = -(m.contact.c + e.exit_rebound) * theta1;
  p.r = m.wheel.radius + m.wheel.equivalence_coefficient * m.wheel.lug_height + e.tread_radius;
  p.b = m.wheel.width;
  p.n = m.soil.n + e.slip_sinkage * i + e.two_sided_sinkage * std::abs(slip.s) + e.skid_sinkage * i_s;
  p.rate = 1.0 + e.rate * m.speed / rate_reference_speed;  // MODEL.md §7: k(v) = k (1 + k_v v / v_ref)
  p.tan_phi = std::tan(m.soil.friction_angle) * p.rate;
  p.cohesion = m.soil.cohesion * p.rate;
  if (e.rim_friction > 0.0 && e.rim_friction < p.tan_phi) {  // the rim-soil interface fails first
    p.cohesion *= e.rim_friction / p.tan_phi;
    p.tan_phi = e.rim_friction;
  }
  p.K = m.soil.shear_modulus * (1.0 + e.slip_shear_modulus * i);
  return p;
}

struct GslHandlerOff {
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  GslHandlerOff() = default;
  GslHandlerOff(const GslHandlerOff&) = delete;
  GslHandlerOff& operator=(const GslHandlerOff&) = delete;
  ~GslHandlerOff() { gsl_set_error_handler(old); }
};

}  // namespace

auto resultants(const Model<double>& m, double theta1, double slip, const Options& o) -> bekker::Resultants<double> {
  return resultants(m, theta1, Slip::from_terra(slip), o);
}

auto resultants(const Model<double>& m, double theta1, const Slip& slip, const Options& o) -> bekker::Resultants<double> {
  const GslHandlerOff guard;
  Workspace ws;
  const Point p = make_point(m, theta1, slip);
  // An absolute floor well below the tolerances checked, for integrals that are near zero (H at
  // the slip where it changes sign): 1e-3 epsrel of the largest stress times the contact arc.
  const double sigma_max = p.sigma(p.theta_m);
  const double scale = (p.cohesion + sigma_max * (1.0 + p.tan_phi)) * (p.theta1 - p.theta2);
  const double epsabs = std::max(o.epsabs, 1e-3 * o.epsrel * scale);
  double v[4];
  for (int k = 0; k < 4; ++k) {
    v[k] = integrate(p, k, p.theta_m, p.theta1, epsabs, o, ws) + integrate(p, k, p.theta2, p.theta_m, epsabs, o, ws);
  }
  const double rb = p.r * p.b;
  return {rb * v[0], rb * v[1], rb * v[2], rb * p.r * v[3]};
}

auto state_at(const Model<double>& m, double theta1, double slip, double load, const Options& o) -> WheelState<double> {
  return state_at(m, theta1, Slip::from_terra(slip), load, o);
}

auto state_at(const Model<double>& m, double theta1, const Slip& slip, double load, const Options& o)
    -> WheelState<double> {
  const bekker::SlipPoint<double> sp = bekker::at_slip(m, slip);
  return bekker::assemble(sp, theta1, resultants(m, theta1, slip, o), load);
}

auto solve(const Model<double>& m, double load, double slip, const Options& o) -> WheelState<double> {
  return solve(m, load, Slip::from_terra(slip), o);
}

auto solve(const Model<double>& m, double load, const Slip& slip, const Options& o) -> WheelState<double> {
  const GslHandlerOff guard;
  struct Ctx {
    const Model<double>* m;
    Slip slip;
    double load;
    Options o;
  } ctx{&m, slip, load, o};
  gsl_function f{[](double t, void* c) {
                   const auto* x = static_cast<const Ctx*>(c);
                   return resultants(*x->m, t, x->slip, x->o).load - x->load;
                 },
                 &ctx};
  // The first crossing of W(theta1) = W (the fast path's rule, equilibrium.hpp): bracketed on a
  // grid of 64 intervals over (0, pi/2] at every slip (four times the fast path's skid scan),
  // then Brent inside it.
  const double top = pi / 2.0;
  constexpr int grid = 64;
  double lo = 1e-12;
  double hi = top;
  bool found = false;
  for (int k = 1; k <= grid && !found; ++k) {
    const double t = top * k / grid;
    if (GSL_FN_EVAL(&f, t) >= 0.0) {
      hi = t;
      found = true;
    } else {
      lo = t;
    }
  }
  if (!found) {
    raise(errc::wheel_buried, "wheel buried (reference path): load " + std::to_string(load) + " N exceeds " +
                                  std::to_string(GSL_FN_EVAL(&f, top) + load) + " N at theta1 = pi/2");
  }
  std::unique_ptr<gsl_root_fsolver, decltype(&gsl_root_fsolver_free)> s(gsl_root_fsolver_alloc(gsl_root_fsolver_brent),
                                                                       &gsl_root_fsolver_free);
  gsl_root_fsolver_set(s.get(), &f, lo, hi);
  double x = 0.0;
  for (int it = 0; it < 200; ++it) {
    gsl_root_fsolver_iterate(s.get());
    x = gsl_root_fsolver_root(s.get());
    const double x_lo = gsl_root_fsolver_x_lower(s.get());
    const double x_up = gsl_root_fsolver_x_upper(s.get());
    if (gsl_root_test_interval(x_lo, x_up, 0.0, o.xtol) == GSL_SUCCESS) break;
  }
  WheelState<double> st = state_at(m, x, slip, load, o);
  return st;
}

}  // namespace terra::reference
