// The sphere–sphere contacts of a force pass in batches: the engine collects up to batch_size
// touching pairs (structure of arrays), one kernel computes the Hertz–Mindlin law on all of them,
// eight at a time with AVX-512F or four with AVX2 where the CPU has them (contact_batch_avx512.cpp,
// contact_batch_avx2.cpp), and the engine adds the results in its own order. The kernel is
// contact.hpp's laws written once more over a lane type T (double, or four or eight doubles): the
// same operations in the same order, every branch a select, so that each lane's result equals the
// scalar law's bit for bit (tests/dem/test_dem_batch.cpp). Why: one contact's law is a chain of
// three square roots and two divisions that the scalar loop waits on; independent contacts side by
// side in one instruction hide it.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "terra/dem/contact.hpp"

namespace terra::dem::detail {

inline constexpr std::size_t batch_size = 32;  // a multiple of 4; ~10 KB of arrays a thread

/// Which of the Hertz–Mindlin laws a batch runs (contact.hpp's concrete laws with viscous damping).
struct BatchLaw {
  bool cdt = false;       ///< CdtRolling (else ConstantTorqueRolling, seed Eq. 26)
  bool torsion = false;   ///< CdtRolling::torsion
  bool liggghts = false;  ///< LiggghtsTangential (else MindlinTangential)
  double omega_min = 1e-12;  ///< ConstantTorqueRolling::omega_min
};

/// The law a concrete Contact type stands for, where the batch kernel has it.
template <class L>
struct batch_law_of {
  static constexpr bool available = false;
};
template <class T, class R>
  requires((std::is_same_v<T, MindlinTangential> || std::is_same_v<T, LiggghtsTangential>) &&
           (std::is_same_v<R, ConstantTorqueRolling> || std::is_same_v<R, CdtRolling>))
struct batch_law_of<Contact<HertzNormal, T, ViscousDamping, R>> {
  static constexpr bool available = true;
  static auto of(const Contact<HertzNormal, T, ViscousDamping, R>& c) -> BatchLaw {
    BatchLaw b;
    b.liggghts = std::is_same_v<T, LiggghtsTangential>;
    if constexpr (std::is_same_v<R, CdtRolling>) {
      b.cdt = true;
      b.torsion = c.rolling.torsion;
    } else {
      b.omega_min = c.rolling.omega_min;
    }
    return b;
  }
};

/// The batch: inputs (d = x_i − x_j with its image shift, |d|², radii, masses, velocities, spins,
/// the history and the pair's coefficients) and outputs (force on i, torques on i and j, the new
/// history), lane by lane. Entries past n are padding (copies of the last contact).
struct ContactBatch {
  using Lane = std::array<double, batch_size>;
  alignas(32) Lane dx, dy, dz, dist2, ri, rj, mi, mj;
  alignas(32) Lane vix, viy, viz, vjx, vjy, vjz, wix, wiy, wiz, wjx, wjy, wjz;
  alignas(32) Lane hx, hy, hz;                        // δ_τ in, then out
  alignas(32) Lane youngs, shear, beta, mu, mu_r;      // PairCoefficients
  alignas(32) Lane fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz;
  std::size_t n = 0;
};

/// Lane `to` of every input array set to lane `from`'s (the padding of a batch).
inline void copy_lane(ContactBatch& b, std::size_t from, std::size_t to) {
  for (ContactBatch::Lane* a : {&b.dx, &b.dy, &b.dz, &b.dist2, &b.ri, &b.rj, &b.mi, &b.mj, &b.vix, &b.viy, &b.viz,
                                &b.vjx, &b.vjy, &b.vjz, &b.wix, &b.wiy, &b.wiz, &b.wjx, &b.wjy, &b.wjz, &b.hx, &b.hy,
                                &b.hz, &b.youngs, &b.shear, &b.beta, &b.mu, &b.mu_r})
    (*a)[to] = (*a)[from];
}

// --- the law over a lane type ---------------------------------------------------------------------

template <class T>
struct V3 {
  T x, y, z;
};
template <class T>
inline auto operator+(const V3<T>& a, const V3<T>& b) -> V3<T> { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T>
inline auto operator-(const V3<T>& a, const V3<T>& b) -> V3<T> { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T>
inline auto operator*(const T& s, const V3<T>& a) -> V3<T> { return {s * a.x, s * a.y, s * a.z}; }
template <class T>
inline auto dot(const V3<T>& a, const V3<T>& b) -> T { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T>
inline auto cross(const V3<T>& a, const V3<T>& b) -> V3<T> {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T, class M>
inline auto pick(const M& m, const V3<T>& a, const V3<T>& b) -> V3<T> {
  return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}

/// The lane operations the kernel needs: Ops<double> here, Ops<v4d> in contact_batch_avx2.cpp.
template <class T>
struct Ops;
template <>
struct Ops<double> {
  static auto splat(double x) -> double { return x; }
  static auto load(const double* p) -> double { return *p; }
  static void store(double* p, double x) { *p = x; }
  static auto sqrt(double x) -> double { return std::sqrt(x); }
  static auto abs(double x) -> double { return std::abs(x); }
  static auto any(bool m) -> bool { return m; }
};

/// One lane group of the batch at offset o: contact.hpp's Contact::operator() with HertzNormal,
/// ViscousDamping, MindlinTangential or LiggghtsTangential and ConstantTorqueRolling or CdtRolling,
/// after geometry.hpp's sphere_sphere_geometry, operation for operation.
template <class T>
inline void batch_lanes(ContactBatch& b, std::size_t o, const BatchLaw& law, double dt) {
  using O = Ops<T>;
  const T zero = O::splat(0.0);
  const V3<T> d{O::load(&b.dx[o]), O::load(&b.dy[o]), O::load(&b.dz[o])};
  const T dist2 = O::load(&b.dist2[o]);
  const T ri = O::load(&b.ri[o]);
  const T rj = O::load(&b.rj[o]);
  const T mi = O::load(&b.mi[o]);
  const T mj = O::load(&b.mj[o]);
  const V3<T> vi{O::load(&b.vix[o]), O::load(&b.viy[o]), O::load(&b.viz[o])};
  const V3<T> vj{O::load(&b.vjx[o]), O::load(&b.vjy[o]), O::load(&b.vjz[o])};
  const V3<T> wi{O::load(&b.wix[o]), O::load(&b.wiy[o]), O::load(&b.wiz[o])};
  const V3<T> wj{O::load(&b.wjx[o]), O::load(&b.wjy[o]), O::load(&b.wjz[o])};
  const T youngs = O::load(&b.youngs[o]);
  const T shear = O::load(&b.shear[o]);
  const T beta = O::load(&b.beta[o]);
  const T mu = O::load(&b.mu[o]);
  const T mu_r = O::load(&b.mu_r[o]);

  // sphere_sphere_geometry
  const T rsum = ri + rj;
  const T dist = O::sqrt(dist2);
  const V3<T> n = (O::splat(1.0) / dist) * d;
  const T overlap = rsum - dist;
  const T inv = O::splat(1.0) / (rsum * (mi + mj));
  const T radius_eff = ri * rj * (mi + mj) * inv;
  const T mass_eff = mi * mj * rsum * inv;
  const T arm_i = ri - O::splat(0.5) * overlap;
  const T arm_j = rj - O::splat(0.5) * overlap;
  const V3<T> v = (vi - vj) - cross(arm_i * wi + arm_j * wj, n);

  // HertzNormal, ViscousDamping
  const T damp = O::splat(-2.0 * std::sqrt(5.0 / 6.0));
  const T a = O::sqrt(radius_eff * overlap);
  const T fne = O::splat(4.0 / 3.0) * youngs * a * overlap;
  const T kn = O::splat(2.0) * youngs * a;
  const T vn = dot(v, n);
  const T fn = fne - damp * beta * O::sqrt(kn * mass_eff) * vn;

  // tangential
  const V3<T> vt = v - dot(v, n) * n;
  V3<T> xi{O::load(&b.hx[o]), O::load(&b.hy[o]), O::load(&b.hz[o])};
  const T kt = O::splat(8.0) * shear * O::sqrt(radius_eff * overlap);
  const T gt = damp * beta * O::sqrt(kt * mass_eff);
  const T dtv = O::splat(dt);
  V3<T> ft;
  if (!law.liggghts) {  // MindlinTangential
    const T xn = dot(xi, n);
    const T before2 = dot(xi, xi);
    const V3<T> cut = xi - xn * n;
    const T eps = xn * xn / before2;
    const T grow = O::splat(1.0) + eps * (O::splat(0.5) + O::splat(0.375) * eps);
    const auto series = eps < O::splat(1e-5);
    V3<T> turned = grow * cut;
    if (O::any((eps >= O::splat(1e-5)) & (xn != zero))) {  // the normal turned far (rare): rescale exactly
      const T after2 = dot(cut, cut);
      const V3<T> rescaled = pick<T>(after2 > zero, O::sqrt(before2 / after2) * cut, V3<T>{zero, zero, zero});
      turned = pick<T>(series, turned, rescaled);
    }
    xi = pick<T>(xn != zero, turned, xi);
    xi = xi + dtv * vt;
    ft = (-kt) * xi - gt * vt;
    const T cap = mu * (fn < zero ? zero : fn);  // std::max(fn, 0)
    const T f2 = dot(ft, ft);
    const auto slides = f2 > cap * cap;
    if (O::any(slides)) {  // the Coulomb cap binds in some lane
      const T f = O::sqrt(f2);
      const V3<T> capped = pick<T>(f > zero, (cap / f) * ft, V3<T>{zero, zero, zero});
      const V3<T> truncated = (O::splat(-1.0) / kt) * (capped + gt * vt);
      ft = pick<T>(slides, capped, ft);
      xi = pick<T>(slides, truncated, xi);
    }
  } else {  // LiggghtsTangential
    xi = xi + dtv * vt;
    xi = xi - dot(xi, n) * n;
    const V3<T> spring_force = (-kt) * xi;
    const T spring = kt * O::sqrt(dot(xi, xi));
    const T cap = mu * O::abs(fn);
    const auto slides = spring > cap;
    ft = spring_force - gt * vt;
    if (O::any(slides)) {
      const V3<T> capped = pick<T>(spring > zero, (cap / spring) * spring_force, V3<T>{zero, zero, zero});
      ft = pick<T>(slides, capped, ft);
      xi = pick<T>(slides, (O::splat(-1.0) / kt) * capped, xi);
    }
  }

  // rolling, from the elastic normal force
  V3<T> tri;
  V3<T> trj;
  const V3<T> none{zero, zero, zero};
  if (!law.cdt) {  // ConstantTorqueRolling
    const T m = (-mu_r) * fne;
    const T floor2 = O::splat(law.omega_min * law.omega_min);
    const T wi2 = dot(wi, wi);
    const T wj2 = dot(wj, wj);
    tri = pick<T>(wi2 > floor2, (m / O::sqrt(wi2)) * wi, none);
    trj = pick<T>(wj2 > floor2, (m / O::sqrt(wj2)) * wj, none);
  } else {  // CdtRolling
    const V3<T> w = wi - wj;
    const T wm = O::sqrt(dot(w, w));
    V3<T> t = (mu_r * fne * radius_eff / wm) * w;
    if (!law.torsion) t = t - dot(t, n) * n;
    const auto spins = wm > zero;
    tri = pick<T>(spins, (O::splat(-1.0) / arm_i) * t, none);
    trj = pick<T>(spins & (arm_j > zero), (O::splat(1.0) / arm_j) * t, none);
  }
  const auto rolls = mu_r != zero;
  tri = pick<T>(rolls, tri, none);
  trj = pick<T>(rolls, trj, none);

  const V3<T> force = fn * n + ft;
  const V3<T> nxf = cross(n, ft);
  const V3<T> ti = arm_i * (tri - nxf);
  const V3<T> tj = arm_j * (trj - nxf);
  O::store(&b.fx[o], force.x);
  O::store(&b.fy[o], force.y);
  O::store(&b.fz[o], force.z);
  O::store(&b.tix[o], ti.x);
  O::store(&b.tiy[o], ti.y);
  O::store(&b.tiz[o], ti.z);
  O::store(&b.tjx[o], tj.x);
  O::store(&b.tjy[o], tj.y);
  O::store(&b.tjz[o], tj.z);
  O::store(&b.hx[o], xi.x);
  O::store(&b.hy[o], xi.y);
  O::store(&b.hz[o], xi.z);
}

/// The whole batch, one contact at a time (the path without AVX2, and the tests' reference).
inline void run_batch_scalar(ContactBatch& b, const BatchLaw& law, double dt) {
  for (std::size_t o = 0; o < b.n; ++o) batch_lanes<double>(b, o, law, dt);
}

/// The whole batch, four contacts at a time (contact_batch_avx2.cpp; needs
/// numerics::simd::available()). The padding lanes up to a multiple of 4 are computed and ignored.
void run_batch_avx2(ContactBatch& b, const BatchLaw& law, double dt);

/// The whole batch, eight contacts at a time while more than four remain, then four
/// (contact_batch_avx512.cpp, contact_batch_avx2.cpp; needs avx512_available()).
void run_batch_avx512(ContactBatch& b, const BatchLaw& law, double dt);
/// The eight-lane groups of run_batch_avx512; returns the first lane left to the four-lane kernel.
auto run_batch_avx512_groups(ContactBatch& b, const BatchLaw& law, double dt) -> std::size_t;
/// Whether this CPU (and the build) has the eight-lane kernel: AVX-512F, checked once.
auto avx512_available() noexcept -> bool;

/// The contacts run_batch computes side by side on this CPU: 8 (AVX-512F), 4 (AVX2) or 1.
auto batch_lanes() noexcept -> int;

/// run_batch_avx512 where the CPU has AVX-512F, else run_batch_avx2 where it has AVX2 (and the
/// build the kernels), else run_batch_scalar.
void run_batch(ContactBatch& b, const BatchLaw& law, double dt);

}  // namespace terra::dem::detail
