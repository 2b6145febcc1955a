// The batch kernel (src/dem/contact_batch.hpp) against the scalar laws of contact.hpp: on random
// contacts covering every branch of the laws (sticking and sliding, net tension, a history with a
// normal part small and large, zero and sub-floor spins, no rolling friction, polydisperse pairs),
// each lane of the kernels (one at a time, four at a time with AVX2 and eight with AVX-512F where
// the CPU has them) must give the scalar law's force, torques and history bit for bit; and the
// engine gives the same state with the batches and without them.
#include <catch2/catch.hpp>

#include <array>
#include <cstring>
#include <random>
#include <vector>

#include "dem/contact_batch.hpp"
#include "terra/dem/engine.hpp"
#include "terra/dem/geometry.hpp"
#include "terra/numerics/simd.hpp"

using terra::dem::Vec3;
namespace dem = terra::dem;
namespace detail = terra::dem::detail;

namespace {

auto same_bits(double a, double b) -> bool { return std::memcmp(&a, &b, sizeof a) == 0; }
auto same_bits(const Vec3& a, const Vec3& b) -> bool {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

struct Case {
  Vec3 d, vi, vj, wi, wj, h;
  double ri, rj, mi, mj;
  dem::PairCoefficients p;
};

auto random_cases(std::size_t n, std::uint32_t seed) -> std::vector<Case> {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> pos(0.0, 1.0);
  auto vec = [&](double s) { return Vec3{s * u(rng), s * u(rng), s * u(rng)}; };
  std::vector<Case> out;
  for (std::size_t k = 0; k < n; ++k) {
    Case c;
    c.ri = 1e-3 * (1.0 + 3.0 * pos(rng));
    c.rj = k % 7 == 0 ? c.ri : 1e-3 * (1.0 + 3.0 * pos(rng));
    const double rho = 2650.0;
    c.mi = rho * 4.18879 * c.ri * c.ri * c.ri;
    c.mj = rho * 4.18879 * c.rj * c.rj * c.rj;
    const Vec3 dir = vec(1.0);
    const double len = std::sqrt(dem::norm2(dir));
    const double overlap = (c.ri + c.rj) * 1e-3 * (0.01 + pos(rng));  // up to 0.1 % of the sum
    c.d = ((c.ri + c.rj - overlap) / len) * dir;
    c.vi = vec(0.5);
    c.vj = vec(0.5);
    if (k % 5 == 1) c.vi = c.vi + (-3.0 / len) * dir;  // separating fast: net tension (F_n < 0)
    c.wi = vec(50.0);
    c.wj = vec(50.0);
    if (k % 11 == 2) c.wj = Vec3{};                 // at rest
    if (k % 13 == 3) c.wi = Vec3{1e-14, 0.0, 0.0};  // below the spin floor
    c.h = vec(1e-6);
    if (k % 3 == 0) c.h = Vec3{};                                         // a new contact
    if (k % 17 == 4) c.h = c.h + (1e-6 / len) * dir;                      // a history far out of the plane
    if (k % 4 == 1) c.h = c.h + (1e-10 / len) * dir;                      // slightly out of the plane
    c.p.youngs_eff = 1e8 * (1.0 + pos(rng));
    c.p.shear_eff = 0.4 * c.p.youngs_eff;
    c.p.beta = -0.1 - 0.5 * pos(rng);
    c.p.friction = k % 2 == 0 ? 0.5 : 1e-3 * pos(rng);  // sticking or sliding
    c.p.rolling_friction = k % 9 == 5 ? 0.0 : 0.3 * pos(rng);
    out.push_back(c);
  }
  return out;
}

template <class Law>
void check_law(const Law& law, std::uint32_t seed) {
  const detail::BatchLaw kernel = detail::batch_law_of<Law>::of(law);
  const std::vector<Case> cases = random_cases(4000, seed);
  const double dt = 3e-6;
  std::size_t mismatches = 0;
  std::size_t slid = 0;
  // batches of every fill: full, and with 1..3 padding lanes after a tail of 8 or of 4 lanes
  const std::array<std::size_t, 6> fills{29, 26, 32, 21, 27, 4};
  std::size_t batches = 0;
  for (std::size_t start = 0; start < cases.size(); start += fills[batches++ % fills.size()]) {
    detail::ContactBatch b;
    b.n = std::min(fills[batches % fills.size()], cases.size() - start);
    for (std::size_t c = 0; c < b.n; ++c) {
      const Case& k = cases[start + c];
      b.dx[c] = k.d.x, b.dy[c] = k.d.y, b.dz[c] = k.d.z, b.dist2[c] = dem::norm2(k.d);
      b.ri[c] = k.ri, b.rj[c] = k.rj, b.mi[c] = k.mi, b.mj[c] = k.mj;
      b.vix[c] = k.vi.x, b.viy[c] = k.vi.y, b.viz[c] = k.vi.z, b.vjx[c] = k.vj.x, b.vjy[c] = k.vj.y, b.vjz[c] = k.vj.z;
      b.wix[c] = k.wi.x, b.wiy[c] = k.wi.y, b.wiz[c] = k.wi.z, b.wjx[c] = k.wj.x, b.wjy[c] = k.wj.y, b.wjz[c] = k.wj.z;
      b.hx[c] = k.h.x, b.hy[c] = k.h.y, b.hz[c] = k.h.z;
      b.youngs[c] = k.p.youngs_eff, b.shear[c] = k.p.shear_eff, b.beta[c] = k.p.beta, b.mu[c] = k.p.friction;
      b.mu_r[c] = k.p.rolling_friction;
    }
    for (std::size_t c = b.n; c % 4 != 0; ++c) detail::copy_lane(b, b.n - 1, c);
    detail::ContactBatch one = b;
    detail::run_batch_scalar(one, kernel, dt);
    detail::ContactBatch four = b;
    if (terra::numerics::simd::available()) detail::run_batch_avx2(four, kernel, dt);
    else four = one;
    detail::ContactBatch eight = b;
    if (detail::avx512_available()) detail::run_batch_avx512(eight, kernel, dt);
    else eight = four;
    for (std::size_t c = 0; c < b.n; ++c) {
      const Case& k = cases[start + c];
      dem::ContactGeometry g;
      dem::sphere_sphere_geometry(k.d, dem::norm2(k.d), k.ri, k.rj, k.mi, k.mj, k.vi, k.vj, k.wi, k.wj, g);
      dem::ContactHistory h{k.h};
      const dem::ContactForce f = law(g, k.p, h, dt);
      const double cap = k.p.friction * std::abs(f.normal_force);
      if (dem::norm2(f.force - f.normal_force * g.normal) >= 0.999 * cap * cap) ++slid;
      for (const detail::ContactBatch* r : {&one, &four, &eight}) {
        const bool ok = same_bits(f.force, Vec3{r->fx[c], r->fy[c], r->fz[c]}) &&
                        same_bits(f.torque_i, Vec3{r->tix[c], r->tiy[c], r->tiz[c]}) &&
                        same_bits(f.torque_j, Vec3{r->tjx[c], r->tjy[c], r->tjz[c]}) &&
                        same_bits(h.tangential_overlap, Vec3{r->hx[c], r->hy[c], r->hz[c]});
        if (!ok) ++mismatches;
      }
    }
  }
  CHECK(mismatches == 0);
  CHECK(slid > 200);  // the cap was exercised
}

}  // namespace

TEST_CASE("The batch kernel is the scalar Hertz-Mindlin law bit for bit, every lane, each rolling law and cap") {
  using Eq26 = dem::HertzMindlin;
  using Cdt = dem::HertzMindlinCdt;
  using Eq26L = dem::Contact<dem::HertzNormal, dem::LiggghtsTangential, dem::ViscousDamping, dem::ConstantTorqueRolling>;
  using CdtL = dem::Contact<dem::HertzNormal, dem::LiggghtsTangential, dem::ViscousDamping, dem::CdtRolling>;
  static_assert(detail::batch_law_of<Eq26>::available && detail::batch_law_of<CdtL>::available);
  static_assert(!detail::batch_law_of<dem::HertzElastic>::available);  // the scalar loop's
  SECTION("eq26, total cap") { check_law(Eq26{}, 1); }
  SECTION("cdt, total cap") { check_law(Cdt{}, 2); }
  SECTION("cdt with torsion, total cap") { check_law(Cdt{.rolling = {.torsion = true}}, 3); }
  SECTION("eq26, LIGGGHTS cap") { check_law(Eq26L{}, 4); }
  SECTION("cdt with torsion, LIGGGHTS cap") { check_law(CdtL{.rolling = {.torsion = true}}, 5); }
}

TEST_CASE("The engine's state is the same to the bit with the contact batches and without them") {
  for (const dem::ForceScheme scheme : {dem::ForceScheme::gather, dem::ForceScheme::buffers}) {
    auto run = [&](bool batch) {
      dem::MaterialTable mt;
      const dem::MaterialId sand = mt.add({5e7, 0.3, 2650.0});
      const dem::MaterialId big = mt.add({1e8, 0.25, 2500.0});
      const dem::MaterialId floor = mt.add(dem::Material::rigid());
      for (const dem::MaterialId a : {sand, big})
        for (const dem::MaterialId b : {sand, big, floor}) mt.set_pair(a, b, {0.5, 0.5, 0.1});
      dem::EngineSettings es;
      es.box = {{0.0, 0.0, 0.0}, {0.04, 0.04, 0.2}, true, true};
      es.skin = 6e-4;
      es.threads = 2;
      es.scheme = scheme;
      es.batch = batch;
      dem::Engine e(mt, es, dem::chosen_contact({}));
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      std::uint32_t id = 0;
      // a loose lattice around one large sphere, falling onto the floor and onto itself: contacts
      // form, slide and part; the large sphere's row is longer than a batch (the scalar fallback)
      const Vec3 centre{0.02, 0.02, 0.012};
      const double big_r = 0.005;
      e.add_sphere(id++, centre, big_r, big);
      for (int z = 0; z < 12; ++z)
        for (int y = 0; y < 20; ++y)
          for (int x = 0; x < 20; ++x) {
            const double r = 7e-4 + 2e-4 * u(rng);
            const Vec3 at{0.002 * (x + 0.5), 0.002 * (y + 0.5), 0.0011 + 0.002 * z};
            if (std::sqrt(dem::norm2(at - centre)) < big_r + r + 2e-5) continue;
            e.add_sphere(id++, at, r, sand, {u(rng) - 0.5, u(rng) - 0.5, -0.3 + u(rng) - 0.5}, {20.0 * (u(rng) - 0.5), 0.0, 0.0});
          }
      e.add_plane({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, floor);
      std::size_t touches = 0;  // contact-steps, sphere–sphere and with the floor
      for (int s = 0; s < 2000; ++s) {
        e.step(2e-6);
        touches += e.stats().sphere_contacts + e.stats().plane_contacts;
      }
      return std::pair{std::move(e), touches};
    };
    const auto [a, touches_a] = run(true);
    const auto [b, touches_b] = run(false);
    CHECK(touches_a > 300000);
    CHECK(touches_a == touches_b);
    const dem::ParticleStore& p = a.particles();
    const dem::ParticleStore& q = b.particles();
    REQUIRE(p.size() == q.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!same_bits(p.position[i], q.position[i]) || !same_bits(p.velocity[i], q.velocity[i]) ||
          !same_bits(p.angular_velocity[i], q.angular_velocity[i]) || !same_bits(p.force[i], q.force[i]))
        ++differ;
    CHECK(differ == 0);
  }
}
