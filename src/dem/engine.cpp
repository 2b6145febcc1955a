// The many-sphere engine (see engine.hpp): force passes, integration, re-sorting (checkpoints: checkpoint.cpp).
#include "terra/dem/engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>

#include "contact_batch.hpp"
#include "terra/dem/geometry.hpp"
#include "terra/dem/integrator.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

#if defined(_OPENMP)
#include <omp.h>
#define TERRA_OMP(...) _Pragma(#__VA_ARGS__)
#else
#define TERRA_OMP(...)
#endif

namespace terra::dem {

namespace {

constexpr std::uint32_t no_index = std::numeric_limits<std::uint32_t>::max();

auto thread_id() noexcept -> int {
#if defined(_OPENMP)
  return omp_get_thread_num();
#else
  return 0;
#endif
}

auto team_size() noexcept -> std::size_t {
#if defined(_OPENMP)
  return static_cast<std::size_t>(omp_get_num_threads());
#else
  return 1;
#endif
}

/// The rows of a force pass in blocks of wall_block: each block's wall loads are summed on their
/// own, in row order, by the one thread that has the block (the same sums for any thread count).
constexpr std::size_t wall_block = 256;
auto wall_blocks(std::size_t n) noexcept -> std::size_t { return (n + wall_block - 1) / wall_block; }

/// Thread t's rows of a force pass on n rows shared by nt threads: contiguous whole blocks of
/// wall_block rows, in thread order, the first (blocks % nt) threads one block more (OpenMP's static
/// schedule over the blocks, written out: the ownership of reactions, own_, is computed for it).
auto row_range(std::size_t n, std::size_t nt, std::size_t t) noexcept -> std::pair<std::size_t, std::size_t> {
  const std::size_t nb = wall_blocks(n);
  const std::size_t q = nb / nt;
  const std::size_t r = nb % nt;
  const std::size_t s = t * q + std::min(t, r);
  return {std::min(n, s * wall_block), std::min(n, (s + q + (t < r ? 1 : 0)) * wall_block)};
}

/// The calling thread's rows of a force pass on n rows, inside a parallel region (row_range).
auto my_rows(std::size_t n) noexcept -> std::pair<std::size_t, std::size_t> {
  return row_range(n, team_size(), static_cast<std::size_t>(thread_id()));
}

template <class T>
void permute(std::vector<T>& v, std::span<const std::uint32_t> order, std::vector<T>& scratch) {
  scratch.resize(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
  v.swap(scratch);
}

}  // namespace

template <class Law>
BasicEngine<Law>::BasicEngine(MaterialTable materials, const EngineSettings& settings, Law law)
    : materials_(std::move(materials)), settings_(settings), law_(law) {
  if (!(settings_.skin > 0.0 && std::isfinite(settings_.skin)))
    raise_field("skin", fmt::format("{}", settings_.skin), "must be > 0 (m)");
  const Vec3& g = settings_.gravity;
  if (!(std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.z)))
    raise_field("gravity", fmt::format("({}, {}, {})", g.x, g.y, g.z), "must be finite (m/s^2)");
  const Box& b = settings_.box;
  if (b.periodic_x && !(b.hi.x > b.lo.x)) raise_field("box x", fmt::format("[{}, {})", b.lo.x, b.hi.x), "must have hi > lo");
  if (b.periodic_y && !(b.hi.y > b.lo.y)) raise_field("box y", fmt::format("[{}, {})", b.lo.y, b.hi.y), "must have hi > lo");
  set_threads(settings_.threads);
}

template <class Law>
void BasicEngine<Law>::set_threads(int threads) {
  if (threads < 1 || threads > 1024) raise_field("threads", fmt::format("{}", threads), "must satisfy 1 <= threads <= 1024");
  settings_.threads = threads;
  mark_owned_reactions();  // the rows' split among the threads changed
}

template <class Law>
auto BasicEngine<Law>::add_sphere(std::uint32_t id, const Vec3& x, double radius, MaterialId m, const Vec3& v,
                                  const Vec3& w) -> std::size_t {
  if (m >= materials_.size()) raise_field("sphere material", fmt::format("{}", m), "must name a material of the table");
  if (!(radius > 0.0 && std::isfinite(radius))) raise_field("sphere radius", fmt::format("{}", radius), "must be > 0 (m)");
  const double density = materials_.material(m).density;
  const double volume_mass = density * radius * radius * radius;  // ∝ the mass: neither 0 (underflow) nor infinite
  if (!(std::isfinite(volume_mass) && volume_mass > 0.0))
    raise_field("sphere radius", fmt::format("{}", radius), "must give a finite, nonzero mass (with the material's density)");
  auto finite = [](const Vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); };
  if (!finite(x)) raise_field("sphere position", fmt::format("({}, {}, {})", x.x, x.y, x.z), "must be finite (m)");
  if (!finite(v)) raise_field("sphere velocity", fmt::format("({}, {}, {})", v.x, v.y, v.z), "must be finite (m/s)");
  if (!finite(w)) raise_field("sphere angular velocity", fmt::format("({}, {}, {})", w.x, w.y, w.z), "must be finite (rad/s)");
  if (id >= 0x80000000u) raise_field("sphere id", fmt::format("{}", id), "must be < 2^31");
  if (id < index_of_.size() && index_of_[id] != no_index)
    raise_field("sphere id", fmt::format("{}", id), "must be unique");
  if (id >= index_of_.size()) index_of_.resize(static_cast<std::size_t>(id) + 1, no_index);
  const std::size_t i = p_.add(x, radius, materials_.material(m).density, m, v, w);
  id_.push_back(id);
  index_of_[id] = static_cast<std::uint32_t>(i);
  if (listed_) collect_histories();  // keep what the old list knew
  listed_ = false;
  ready_ = false;
  return i;
}

template <class Law>
auto BasicEngine<Law>::add_plane(const Vec3& point, const Vec3& normal, MaterialId m) -> std::size_t {
  if (m >= materials_.size()) raise_field("plane material", fmt::format("{}", m), "must name a material of the table");
  const double l = norm(normal);
  if (!(l > 0.0 && std::isfinite(l))) raise_field("plane normal", fmt::format("({}, {}, {})", normal.x, normal.y, normal.z), "must be nonzero");
  // plane_xi_ is [plane * n + i]: append a zero block for the new plane (the particle count is unchanged)
  const std::size_t n = p_.size();
  plane_xi_.resize((planes_.size() + 1) * n);
  std::fill(plane_xi_.begin() + static_cast<std::ptrdiff_t>(planes_.size() * n), plane_xi_.end(), Vec3{});
  planes_.push_back({point, (1.0 / l) * normal, m, {}});
  size_wall_arrays();
  ready_ = false;
  return planes_.size() - 1;
}

template <class Law>
auto BasicEngine<Law>::add_cylinder(const CylinderWall& c) -> std::size_t {
  if (c.material >= materials_.size())
    raise_field("cylinder material", fmt::format("{}", c.material), "must name a material of the table");
  const double l = norm(c.axis);
  if (!(l > 0.0 && std::isfinite(l)))
    raise_field("cylinder axis", fmt::format("({}, {}, {})", c.axis.x, c.axis.y, c.axis.z), "must be nonzero");
  if (!(c.radius > 0.0 && std::isfinite(c.radius))) raise_field("cylinder radius", fmt::format("{}", c.radius), "must be > 0 (m)");
  if (!(c.length > 0.0 && std::isfinite(c.length))) raise_field("cylinder length", fmt::format("{}", c.length), "must be > 0 (m)");
  const Vec3& v = c.velocity;
  if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)))
    raise_field("cylinder velocity", fmt::format("({}, {}, {})", v.x, v.y, v.z), "must be finite (m/s)");
  const std::size_t n = p_.size();
  cyl_xi_.resize((cylinders_.size() + 1) * n);
  std::fill(cyl_xi_.begin() + static_cast<std::ptrdiff_t>(cylinders_.size() * n), cyl_xi_.end(), Vec3{});
  CylinderWall w = c;
  w.axis = (1.0 / l) * c.axis;
  cylinders_.push_back(w);
  size_wall_arrays();
  ready_ = false;
  return cylinders_.size() - 1;
}

template <class Law>
void BasicEngine<Law>::set_plane_velocity(std::size_t plane, const Vec3& v) {
  if (plane >= planes_.size()) raise_field("plane", fmt::format("{}", plane), fmt::format("must be < {}", planes_.size()));
  if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)))
    raise_field("plane velocity", fmt::format("({}, {}, {})", v.x, v.y, v.z), "must be finite (m/s)");
  planes_[plane].velocity = v;
  ready_ = false;  // the relative velocities (damping) change
}

template <class Law>
void BasicEngine<Law>::set_cylinder_velocity(std::size_t cylinder, const Vec3& v) {
  if (cylinder >= cylinders_.size())
    raise_field("cylinder", fmt::format("{}", cylinder), fmt::format("must be < {}", cylinders_.size()));
  if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)))
    raise_field("cylinder velocity", fmt::format("({}, {}, {})", v.x, v.y, v.z), "must be finite (m/s)");
  cylinders_[cylinder].velocity = v;
  ready_ = false;
}

template <class Law>
auto BasicEngine<Law>::add_mesh(const TriangleMesh& mesh, const Vec3& point, MaterialId m, bool one_sided,
                                std::string_view name) -> std::size_t {
  if (m >= materials_.size()) raise_field("mesh material", fmt::format("{}", m), "must name a material of the table", name);
  if (!(std::isfinite(point.x) && std::isfinite(point.y) && std::isfinite(point.z)))
    raise_field("mesh point", fmt::format("({}, {}, {})", point.x, point.y, point.z), "must be finite (m)", name);
  if (mesh.triangles.empty()) raise_field("mesh triangles", "0", "a mesh wall needs at least one triangle", name);
  TriangleMesh body = mesh;
  for (Vec3& v : body.vertices) v -= point;
  detail::MeshState st;
  st.topology = build_topology(body, name);
  st.wall.point = point;
  st.wall.material = m;
  st.wall.one_sided = one_sided;
  st.point_at_build = point;
  meshes_.push_back(std::move(st));
  if (wall_part_.size() != wall_count() * wall_blocks(p_.size())) size_wall_arrays();
  listed_ = false;  // the candidate lists are built with the neighbour list
  ready_ = false;
  return meshes_.size() - 1;
}

template <class Law>
void BasicEngine<Law>::set_mesh_motion(std::size_t mesh, const Vec3& v, const Vec3& omega) {
  if (mesh >= meshes_.size()) raise_field("mesh", fmt::format("{}", mesh), fmt::format("must be < {}", meshes_.size()));
  if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)))
    raise_field("mesh velocity", fmt::format("({}, {}, {})", v.x, v.y, v.z), "must be finite (m/s)");
  if (!(std::isfinite(omega.x) && std::isfinite(omega.y) && std::isfinite(omega.z)))
    raise_field("mesh angular velocity", fmt::format("({}, {}, {})", omega.x, omega.y, omega.z), "must be finite (rad/s)");
  meshes_[mesh].wall.velocity = v;
  meshes_[mesh].wall.angular_velocity = omega;
  ready_ = false;
}

template <class Law>
void BasicEngine<Law>::steer_mesh(std::size_t mesh, const Vec3& v, const Vec3& omega) {
  const bool ready = ready_;
  set_mesh_motion(mesh, v, omega);
  ready_ = ready;
}

template <class Law>
void BasicEngine<Law>::size_wall_arrays() {
  const std::size_t walls = wall_count();
  const std::size_t n = p_.size();
  wall_part_.assign(walls * wall_blocks(n), WallLoad{});
  plane_load_.resize(planes_.size());
  cylinder_load_.resize(cylinders_.size());
  mesh_load_.resize(meshes_.size());
  mark_wall_histories();
}

template <class Law>
void BasicEngine<Law>::mark_wall_histories() {
  // From the histories themselves, after anything that resizes or reorders them; the passes keep
  // the marks (a sphere's history with a wall it does not touch is cleared only where marked).
  const std::size_t n = p_.size();
  wall_hist_.assign((planes_.size() + cylinders_.size()) * n, 0);
  auto mark = [&](const std::vector<Vec3>& xi, std::size_t offset) {
    for (std::size_t k = 0; k < xi.size() && offset + k < wall_hist_.size(); ++k)
      wall_hist_[offset + k] = (std::bit_cast<std::uint64_t>(xi[k].x) | std::bit_cast<std::uint64_t>(xi[k].y) |
                                std::bit_cast<std::uint64_t>(xi[k].z)) != 0
                                   ? 1
                                   : 0;
  };
  mark(plane_xi_, 0);
  mark(cyl_xi_, planes_.size() * n);
}

// The wall loads: the blocks' sums (each made in row order by the row pass) added in block order,
// one wall after the other: the same sums for any thread count.
template <class Law>
void BasicEngine<Law>::sum_wall_loads() {
  const std::size_t np = planes_.size();
  const std::size_t nc = cylinders_.size();
  const std::size_t blocks = wall_blocks(p_.size());
  for (std::size_t w = 0; w < wall_count(); ++w) {
    WallLoad l;
    for (std::size_t b = 0; b < blocks; ++b) {
      const WallLoad& q = wall_part_[w * blocks + b];
      l.force += q.force;
      l.torque += q.torque;
      l.contacts += q.contacts;
    }
    if (w < np) plane_load_[w] = l;
    else if (w < np + nc) cylinder_load_[w - np] = l;
    else mesh_load_[w - np - nc] = l;
  }
}

template <class Law>
void BasicEngine<Law>::collect_histories() {
  // Carry every nonzero δ_τ by id pair (a zero history is what a new contact starts with anyway).
  carried_.clear();
  const std::size_t n = list_.start.empty() ? 0 : list_.start.size() - 1;
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = list_.start[i]; k < list_.start[i + 1]; ++k)
      if (!(xi_[k] == Vec3{})) carried_.push_back({id_[i], id_[list_.j[k]], xi_[k]});
}

// own_[j] = 1 where every list entry naming j lies in one thread's rows of the force pass
// (row_range for settings_.threads): its reactions can be summed straight into racc_[j].
template <class Law>
void BasicEngine<Law>::mark_owned_reactions() {
  const std::size_t n = p_.size();
  const auto nt = static_cast<std::size_t>(std::max(settings_.threads, 1));
  own_.assign(n, 1);
  all_owned_ = true;
  racc_.assign(n, Vec3{});
  tacc_.assign(n, Vec3{});
  if (list_.rstart.size() != n + 1) return;
  // entry_end[t]: the end of thread t's entries
  std::vector<std::uint32_t> entry_end(nt);
  for (std::size_t t = 0; t < nt; ++t) entry_end[t] = list_.start[row_range(n, nt, t).second];
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint32_t r0 = list_.rstart[j];
    const std::uint32_t r1 = list_.rstart[j + 1];
    if (r0 == r1) continue;
    const std::uint32_t first = list_.rentry[r0];
    const auto t = static_cast<std::size_t>(std::upper_bound(entry_end.begin(), entry_end.end(), first) - entry_end.begin());
    own_[j] = static_cast<std::uint8_t>(t < nt && list_.rentry[r1 - 1] < entry_end[t]);
    all_owned_ = all_owned_ && own_[j] != 0;
  }
}

template <class Law>
void BasicEngine<Law>::rebuild() {
  const std::size_t n = p_.size();
  const std::size_t old_n = list_.start.empty() ? 0 : list_.start.size() - 1;
  if (listed_ && old_n == n) collect_histories();
  // Wall histories follow the old order: fix their size for added particles (new ones start at 0).
  auto resize_blocks = [n](std::vector<Vec3>& xi, std::size_t walls) {
    if (xi.size() == walls * n) return;
    std::vector<Vec3> resized(walls * n);
    const std::size_t have = walls == 0 ? 0 : xi.size() / walls;
    for (std::size_t w = 0; w < walls; ++w)
      for (std::size_t i = 0; i < std::min(have, n); ++i) resized[w * n + i] = xi[w * have + i];
    xi.swap(resized);
  };
  resize_blocks(plane_xi_, planes_.size());
  resize_blocks(cyl_xi_, cylinders_.size());
  if (!meshes_.empty()) mesh_slot_.resize(n * mesh_slots);  // added spheres: no contacts yet
  if (wall_part_.size() != wall_count() * wall_blocks(n)) size_wall_arrays();

  CellGrid::wrap(settings_.box, p_.position);
  double rmax = 0.0;
  for (double r : p_.radius) rmax = std::max(rmax, r);
  grid_.bin(settings_.box, p_.position, 2.0 * rmax + settings_.skin);
  const std::span<const std::uint32_t> order = grid_.order();

  permute(p_.position, order, scratch3_);
  permute(p_.velocity, order, scratch3_);
  permute(p_.angular_velocity, order, scratch3_);
  permute(p_.force, order, scratch3_);
  permute(p_.torque, order, scratch3_);
  permute(p_.radius, order, scratch1_);
  permute(p_.mass, order, scratch1_);
  permute(p_.inv_mass, order, scratch1_);
  permute(p_.inv_inertia, order, scratch1_);
  permute(p_.material, order, scratch_material_);
  permute(id_, order, scratch_id_);
  auto permute_blocks = [&](std::vector<Vec3>& xi, std::size_t walls) {
    for (std::size_t w = 0; w < walls; ++w) {
      scratch3_.resize(n);
      for (std::size_t k = 0; k < n; ++k) scratch3_[k] = xi[w * n + order[k]];
      std::copy(scratch3_.begin(), scratch3_.begin() + static_cast<std::ptrdiff_t>(n),
                xi.begin() + static_cast<std::ptrdiff_t>(w * n));
    }
  };
  permute_blocks(plane_xi_, planes_.size());
  permute_blocks(cyl_xi_, cylinders_.size());
  mark_wall_histories();
  if (!meshes_.empty()) {
    std::vector<detail::MeshSlot> slots(n * mesh_slots);
    for (std::size_t k = 0; k < n; ++k)
      std::copy_n(mesh_slot_.begin() + static_cast<std::ptrdiff_t>(order[k] * mesh_slots), mesh_slots,
                  slots.begin() + static_cast<std::ptrdiff_t>(k * mesh_slots));
    mesh_slot_.swap(slots);
  }
  for (std::size_t i = 0; i < n; ++i) index_of_[id_[i]] = static_cast<std::uint32_t>(i);
  one_material_ = n > 0 && std::all_of(p_.material.begin(), p_.material.end(),
                                       [&](MaterialId m) { return m == p_.material[0]; })
                      ? static_cast<int>(p_.material[0])
                      : -1;

  grid_.build(settings_.box, p_.position, p_.radius, settings_.skin, list_);
  const std::size_t m = list_.entries();
  xi_.assign(m, Vec3{});
  fj_.resize(m);
  tj_.resize(m);
  mark_owned_reactions();
  // Carry the histories through the permutation by id: the pair is in a's row or in b's row.
  for (const Carried& c : carried_) {
    if (c.a >= index_of_.size() || c.b >= index_of_.size()) continue;
    const std::uint32_t ia = index_of_[c.a];
    const std::uint32_t ib = index_of_[c.b];
    if (ia == no_index || ib == no_index) continue;
    bool found = false;
    for (std::uint32_t k = list_.start[ia]; k < list_.start[ia + 1] && !found; ++k)
      if (list_.j[k] == ib) {
        xi_[k] = c.xi;
        found = true;
      }
    for (std::uint32_t k = list_.start[ib]; k < list_.start[ib + 1] && !found; ++k)
      if (list_.j[k] == ia) {
        xi_[k] = -c.xi;  // seen from the other body
        found = true;
      }
  }
  carried_.clear();
  x0_ = p_.position;
  listed_ = true;
  stats_.list_entries = m;
  ++stats_.rebuilds;
  if (!meshes_.empty()) build_mesh_lists();
}

template <class Law>
void BasicEngine<Law>::build_mesh_lists() {
  const std::size_t n = p_.size();
  double rmax = 0.0;
  for (double r : p_.radius) rmax = std::max(rmax, r);
  const double reach = rmax + settings_.skin;
  for (detail::MeshState& M : meshes_) {
    M.point_at_build = M.wall.point;
    M.turned = 0.0;
    if (M.reach == reach && !M.cell_start.empty()) continue;
    // The body-frame grid: each triangle goes into every cell its box, grown by reach, overlaps,
    // so a centre's own cell lists every triangle within reach of it. Cells >= 2 reach, and at
    // most ~2 million of them.
    const MeshTopology& T = M.topology;
    Vec3 lo{1e300, 1e300, 1e300};
    Vec3 hi{-1e300, -1e300, -1e300};
    for (const Vec3& v : T.vertices) {
      lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)};
      hi = {std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
    }
    lo -= Vec3{reach, reach, reach};
    hi += Vec3{reach, reach, reach};
    const Vec3 span = hi - lo;
    const double cell = std::max(2.0 * reach, std::cbrt(span.x * span.y * span.z / 2e6));
    M.lo = lo;
    M.cell = cell;
    M.reach = reach;
    for (int a = 0; a < 3; ++a) {
      const double extent = a == 0 ? span.x : a == 1 ? span.y : span.z;
      M.dims[static_cast<std::size_t>(a)] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(extent / cell)));
    }
    const auto cells = static_cast<std::size_t>(M.dims[0] * M.dims[1] * M.dims[2]);
    auto range = [&](const detail::MeshState& S, const MeshTopology::Triangle& t, std::array<std::int64_t, 6>& r) {
      for (int a = 0; a < 3; ++a) {
        auto coord = [a](const Vec3& v) { return a == 0 ? v.x : a == 1 ? v.y : v.z; };
        const double mn = std::min({coord(t.v[0]), coord(t.v[1]), coord(t.v[2])}) - reach - coord(S.lo);
        const double mx = std::max({coord(t.v[0]), coord(t.v[1]), coord(t.v[2])}) + reach - coord(S.lo);
        const std::int64_t d = S.dims[static_cast<std::size_t>(a)];
        r[static_cast<std::size_t>(2 * a)] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(mn / S.cell)), 0, d - 1);
        r[static_cast<std::size_t>(2 * a + 1)] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(mx / S.cell)), 0, d - 1);
      }
    };
    auto for_cells = [&](std::size_t t, auto&& f) {
      std::array<std::int64_t, 6> r{};
      range(M, T.triangles[t], r);
      for (std::int64_t z = r[4]; z <= r[5]; ++z)
        for (std::int64_t y = r[2]; y <= r[3]; ++y)
          for (std::int64_t x = r[0]; x <= r[1]; ++x) f(static_cast<std::size_t>((z * M.dims[1] + y) * M.dims[0] + x));
    };
    M.cell_start.assign(cells + 1, 0);
    for (std::size_t t = 0; t < T.triangles.size(); ++t) for_cells(t, [&](std::size_t c) { ++M.cell_start[c + 1]; });
    for (std::size_t c = 0; c < cells; ++c) M.cell_start[c + 1] += M.cell_start[c];
    M.cell_tri.resize(M.cell_start[cells]);
    std::vector<std::uint32_t> fill(M.cell_start.begin(), M.cell_start.end() - 1);
    for (std::size_t t = 0; t < T.triangles.size(); ++t)
      for_cells(t, [&](std::size_t c) { M.cell_tri[fill[c]++] = static_cast<std::uint32_t>(t); });
  }
  // Candidates: (sphere, triangle) pairs closer than r + skin, sphere by sphere.
  mesh_start_.assign(n + 1, 0);
  mesh_cand_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const double reach_i = p_.radius[i] + settings_.skin;
    for (std::size_t q = 0; q < meshes_.size(); ++q) {
      const detail::MeshState& M = meshes_[q];
      const Vec3 b = mul_transposed(M.wall.rotation, p_.position[i] - M.wall.point) - M.lo;
      const std::array<double, 3> u{b.x / M.cell, b.y / M.cell, b.z / M.cell};
      std::array<std::int64_t, 3> c{};
      bool inside = true;
      for (std::size_t a = 0; a < 3; ++a) {
        inside = inside && u[a] >= 0.0 && u[a] < static_cast<double>(M.dims[a]);
        c[a] = inside ? static_cast<std::int64_t>(u[a]) : 0;
      }
      if (!inside) continue;
      const auto cell = static_cast<std::size_t>((c[2] * M.dims[1] + c[1]) * M.dims[0] + c[0]);
      const Vec3 bc = b + M.lo;
      for (std::uint32_t k = M.cell_start[cell]; k < M.cell_start[cell + 1]; ++k) {
        const MeshTopology::Triangle& t = M.topology.triangles[M.cell_tri[k]];
        const ClosestPoint cp = closest_point_on_triangle(bc, t.v[0], t.v[1], t.v[2]);
        if (norm2(bc - cp.point) < reach_i * reach_i)
          mesh_cand_.push_back({static_cast<std::uint32_t>(q), M.cell_tri[k]});
      }
    }
    mesh_start_[i + 1] = static_cast<std::uint32_t>(mesh_cand_.size());
    // A sphere without candidates has no mesh contact until the next build: its slots are emptied
    // here once (as its next pass would), and the passes skip it (wall_contacts). The slots in use
    // are always the first ones.
    detail::MeshSlot* const slot = mesh_slot_.data() + i * mesh_slots;
    if (mesh_start_[i + 1] == mesh_start_[i] && slot[0].mesh != detail::MeshSlot{}.mesh)
      std::fill(slot, slot + mesh_slots, detail::MeshSlot{});
  }
  xm0_ = p_.position;
  stats_.mesh_candidates = mesh_cand_.size();
  ++stats_.mesh_rebuilds;
}

namespace detail {
// The contact row of sphere i: its half-list pairs and its walls (planes, cylinders). Forces and torques on i are
// summed in fi, ti; each pair's reaction on j goes to sink(k, j, force_on_j, torque_on_j), and
// to no_contact(k) when the entry does not touch. One body for both schemes; raw pointers so the
// compiler keeps everything in registers across the stores.
struct RowData {
  const Vec3* x;
  const Vec3* v;
  const Vec3* w;
  const double* r;
  const double* m;
  const MaterialId* mat;
  const std::uint32_t* start;
  const std::uint32_t* nj;
  const std::uint8_t* image;
  const Vec3* shifts;
  Vec3* xi;
  const Plane* planes;
  std::size_t nplanes;
  Vec3* plane_xi;
  const CylinderWall* cylinders;
  std::size_t ncylinders;
  Vec3* cyl_xi;
  const MeshState* meshes;
  std::size_t nmeshes;
  const std::uint32_t* mesh_start;
  const MeshCandidate* mesh_cand;
  MeshSlot* mesh_slot;
  WallLoad* wall_part;       // [(planes + cylinders + mesh) * blocks + i / wall_block]: the blocks' loads
  std::size_t blocks;
  std::uint8_t* wall_hist;   // [(planes + cylinders) * n + i]: 0 where that history is +0
  std::size_t n;
  const PairCoefficients* single;  // the sphere-sphere coefficients when every sphere has one material
  const MaterialTable* mt;
};

}  // namespace detail

namespace {
using detail::batch_law_of;
using detail::batch_size;
using detail::BatchLaw;
using detail::ContactBatch;
using detail::copy_lane;
using detail::run_batch;
using detail::MeshCandidate;
using detail::MeshSlot;
using detail::MeshState;
using detail::RowData;

// A wall history cleared at separation, touched only where it is marked (not +0): most spheres are
// far from most walls, and a load or store of 24 bytes per wall and sphere and step is memory
// traffic for nothing.
[[gnu::always_inline]] inline void clear_history(Vec3& xi, std::uint8_t& marked) {
  if (marked != 0) {
    xi = Vec3{};
    marked = 0;
  }
}

// Whether a half-list pair whose centres are d apart (dist2 = |d|²) touches: not apart, and not
// coincident (no normal). Without a branch of its own, for the batches' collection.
[[gnu::always_inline]] inline auto touching(double dist2, double rsum) -> bool {
  return (dist2 < rsum * rsum) & (dist2 > 0.0);
}

// Contacts counted per thread (summed once per pass).
struct Counts {
  std::size_t sphere = 0, plane = 0, cylinder = 0, mesh = 0;
};

// Sphere i's half-list pairs, one after the other with the scalar law (sphere_contacts), or
// collected into a ContactBatch (batched_rows, below).
template <bool Update, class Law, class Sink, class Miss>
[[gnu::always_inline]] inline void sphere_contacts(const RowData& D, const Law& law, double dt, std::size_t i, Vec3& fi,
                                                   Vec3& ti, Counts& counts, Sink&& sink, Miss&& no_contact) {
  const Vec3 xi = D.x[i];
  const double ri = D.r[i];
  const double mi = D.m[i];
  const Vec3 vi = D.v[i];
  const Vec3 wi = D.w[i];
  ContactGeometry geo;
  for (std::uint32_t k = D.start[i]; k < D.start[i + 1]; ++k) {
    const std::uint32_t j = D.nj[k];
    const Vec3 d = xi - D.x[j] - D.shifts[D.image[k]];
    const double dist2 = norm2(d);
    const double rj = D.r[j];
    if (!touching(dist2, ri + rj)) {
      if constexpr (Update) D.xi[k] = Vec3{};  // separation clears the history
      no_contact(k, j);
      continue;
    }
    sphere_sphere_geometry(d, dist2, ri, rj, mi, D.m[j], vi, D.v[j], wi, D.w[j], geo);
    const PairCoefficients& pc = D.single != nullptr ? *D.single : D.mt->pair(D.mat[i], D.mat[j]);
    ContactHistory h{D.xi[k]};
    const ContactForce c = law(geo, pc, h, dt);
    if constexpr (Update) D.xi[k] = h.tangential_overlap;
    fi += c.force;
    ti += c.torque_i;
    sink(k, j, -c.force, c.torque_j);
    ++counts.sphere;
  }
}

// Sphere i's walls: planes, cylinders, meshes.
template <bool Update, class Law>
[[gnu::always_inline]] inline void wall_contacts(const RowData& D, const Law& law, double dt, std::size_t i, Vec3& fi,
                                                 Vec3& ti, Counts& counts) {
  const Vec3 xi = D.x[i];
  const double ri = D.r[i];
  const double mi = D.m[i];
  const Vec3 vi = D.v[i];
  const Vec3 wi = D.w[i];
  ContactGeometry geo;
  // Walls: geometry.hpp's wall geometry, the law as for a plane (R_j, m_j infinite). The force on
  // the wall and its moment about the wall's point, −((x_i − p) × F_i + τ_i) (so that sphere + wall
  // conserve angular momentum), are added to the load of the wall's block of rows.
  // The law on the wall geometry in geo (a wall is not spinning), the history in xi_w, and the
  // wall's index.
  // this sphere's block's load on a wall
  auto load_of = [&D, block = i / wall_block](std::size_t wall) -> WallLoad& {
    return D.wall_part[wall * D.blocks + block];
  };
  auto wall_contact = [&](MaterialId wall_material, const Vec3& wall_point, Vec3& xi_w, std::size_t wall) {
    const PairCoefficients& pc = D.mt->pair(D.mat[i], wall_material);
    ContactHistory h{xi_w};
    const ContactForce c = law(geo, pc, h, dt);
    if constexpr (Update) xi_w = h.tangential_overlap;
    fi += c.force;
    ti += c.torque_i;
    WallLoad& load = load_of(wall);
    load.force += -c.force;
    load.torque += -(cross(xi - wall_point, c.force) + c.torque_i);
    ++load.contacts;
  };
  for (std::size_t q = 0; q < D.nplanes; ++q) {
    const Plane& pl = D.planes[q];
    const double hgt = dot(xi - pl.point, pl.normal);
    const double delta = ri - hgt;
    Vec3& pxi = D.plane_xi[q * D.n + i];
    const std::size_t slot = q * D.n + i;
    if (!(delta > 0.0)) {
      if constexpr (Update) clear_history(pxi, D.wall_hist[slot]);
      continue;
    }
    sphere_wall_geometry(pl.normal, delta, hgt, ri, mi, vi, wi, pl.velocity, geo);
    wall_contact(pl.material, pl.point, pxi, q);
    if constexpr (Update) D.wall_hist[slot] = 1;
    ++counts.plane;
  }
  for (std::size_t q = 0; q < D.ncylinders; ++q) {
    const CylinderWall& cw = D.cylinders[q];
    Vec3& cxi = D.cyl_xi[q * D.n + i];
    const std::size_t slot = (D.nplanes + q) * D.n + i;
    Vec3 normal;
    double delta = 0.0;
    double arm = 0.0;
    if (!sphere_cylinder_contact(xi, ri, cw, normal, delta, arm)) {
      if constexpr (Update) clear_history(cxi, D.wall_hist[slot]);
      continue;
    }
    sphere_wall_geometry(normal, delta, arm, ri, mi, vi, wi, cw.velocity, geo);
    wall_contact(cw.material, cw.point, cxi, D.nplanes + q);
    if constexpr (Update) D.wall_hist[slot] = 1;
    ++counts.cylinder;
  }
  if (D.nmeshes == 0) return;
  // Meshes: the contacts among the candidates (mesh.hpp's rules; a point found twice, as rounding
  // can make it at a shared edge or vertex, counts once), each with the history of the nearest
  // previous contact point on the same mesh within r/2.
  // Most spheres have no candidate (they are far from every mesh): for them nothing is written.
  // A sphere touching a mesh at several points adds each to the block's load, and counts once.
  const std::size_t base = D.nplanes + D.ncylinders;
  if (D.mesh_start[i] == D.mesh_start[i + 1]) return;  // its slots are empty (build_mesh_lists)
  MeshSlot* const old = D.mesh_slot + i * mesh_slots;
  struct Hit {
    std::uint32_t mesh;
    Vec3 normal;      // world
    Vec3 point_body;  // the contact point, body frame
    double dist;
  };
  std::array<Hit, mesh_slots> hits;  // the first nh are set
  std::size_t nh = 0;
  std::uint32_t current = 0xffffffffU;
  Vec3 bc;
  const double same2 = 1e-18 * ri * ri;
  for (std::uint32_t k = D.mesh_start[i]; k < D.mesh_start[i + 1]; ++k) {
    const MeshCandidate mc = D.mesh_cand[k];
    const MeshState& M = D.meshes[mc.mesh];
    if (mc.mesh != current) {
      current = mc.mesh;
      bc = mul_transposed(M.wall.rotation, xi - M.wall.point);
    }
    Vec3 nb;
    Vec3 pb;
    double dist = 0.0;
    if (!mesh_feature_contact(M.topology, mc.tri, bc, ri, M.wall.one_sided, nb, pb, dist)) continue;
    bool seen = false;
    for (std::size_t h = 0; h < nh && !seen; ++h) seen = hits[h].mesh == mc.mesh && norm2(hits[h].point_body - pb) < same2;
    if (seen || nh == mesh_slots) continue;
    hits[nh++] = {mc.mesh, mul(M.wall.rotation, nb), pb, dist};
  }
  std::array<MeshSlot, mesh_slots> next{};
  unsigned used = 0;
  for (std::size_t h = 0; h < nh; ++h) {
    const Hit& H = hits[h];
    const MeshWall& W = D.meshes[H.mesh].wall;
    std::size_t best = mesh_slots;
    double best2 = 0.25 * ri * ri;
    for (std::size_t s = 0; s < mesh_slots; ++s) {
      if ((used & (1U << s)) != 0 || old[s].mesh != H.mesh) continue;
      const double d2 = norm2(old[s].point - H.point_body);
      if (d2 < best2) {
        best2 = d2;
        best = s;
      }
    }
    ContactHistory hist{};
    if (best < mesh_slots) {
      used |= 1U << best;
      hist.tangential_overlap = old[best].xi;
    }
    const Vec3 contact = xi - H.dist * H.normal;
    const Vec3 wall_velocity = W.velocity + cross(W.angular_velocity, contact - W.point);
    sphere_wall_geometry(H.normal, ri - H.dist, H.dist, ri, mi, vi, wi, wall_velocity, geo);
    const PairCoefficients& pc = D.mt->pair(D.mat[i], W.material);
    const ContactForce c = law(geo, pc, hist, dt);
    fi += c.force;
    ti += c.torque_i;
    WallLoad& load = load_of(base + H.mesh);
    load.force += -c.force;
    load.torque += -(cross(xi - W.point, c.force) + c.torque_i);
    bool again = false;  // an earlier hit of this sphere on the same mesh
    for (std::size_t e = 0; e < h; ++e) again = again || hits[e].mesh == H.mesh;
    if (!again) ++load.contacts;
    next[h] = {H.point_body, hist.tangential_overlap, H.mesh};
    ++counts.mesh;
  }
  if constexpr (Update) std::copy(next.begin(), next.end(), old);
}

// One row with the scalar law: its pairs, its walls, finish(i, fi, ti); start(i) its first force.
template <bool Update, class Law, class Start, class Sink, class Miss, class Finish>
[[gnu::always_inline]] inline void scalar_row(const RowData& D, const Law& law, double dt, std::size_t i,
                                              Counts& counts, Start&& start, Sink&& sink, Miss&& no_contact,
                                              Finish&& finish) {
  Vec3 fi = start(i);
  Vec3 ti{};
  sphere_contacts<Update>(D, law, dt, i, fi, ti, counts, sink, no_contact);
  wall_contacts<Update>(D, law, dt, i, fi, ti, counts);
  finish(i, fi, ti);
}

// The rows of a force pass for a law the batch kernel has (contact_batch.hpp), inside the parallel
// region: each thread walks its rows (the static schedule of a row loop, as without batches),
// collects the touching pairs of consecutive rows into one batch, runs the kernel when the batch
// is full, and then finishes those rows in order: their pairs' results in entry order, their walls,
// finish(i, fi, ti). Every sum is made in the same order as the row loop's (the kernel equals the
// scalar law bit for bit), so the results are those of sphere_contacts. start(i) is the row's
// first force (gravity, or zero). The loop has no barrier at its end: the caller places one.
template <bool Update, class Law, class Start, class Sink, class Miss, class Finish>
[[gnu::always_inline]] inline void batched_rows(const RowData& D, const Law& law, const BatchLaw& kernel, double dt,
                                                std::int64_t nn, Counts& counts, Start&& start, Sink&& sink,
                                                Miss&& no_contact, Finish&& finish) {
  ContactBatch b;
  std::array<std::uint32_t, batch_size> entry{};  // list entry and partner of each batch lane
  std::array<std::uint32_t, batch_size> partner{};
  constexpr std::size_t max_rows = 2 * batch_size;
  std::array<std::uint32_t, max_rows> rows{};
  std::array<std::uint32_t, max_rows + 1> first{};
  std::size_t nrows = 0;
  if (D.single != nullptr) {
    for (std::size_t c = 0; c < batch_size; ++c) {
      b.youngs[c] = D.single->youngs_eff;
      b.shear[c] = D.single->shear_eff;
      b.beta[c] = D.single->beta;
      b.mu[c] = D.single->friction;
      b.mu_r[c] = D.single->rolling_friction;
    }
  }
  auto flush = [&] {
    first[nrows] = static_cast<std::uint32_t>(b.n);
    if (b.n > 0) {
      // The touching pairs' bodies and coefficients (a loop without unpredictable branches).
      for (std::size_t r = 0; r < nrows; ++r) {
        const std::size_t i = rows[r];
        const double ri = D.r[i];
        const double mi = D.m[i];
        const Vec3 vi = D.v[i];
        const Vec3 wi = D.w[i];
        for (std::uint32_t c = first[r]; c < first[r + 1]; ++c) {
          const std::uint32_t j = partner[c];
          b.ri[c] = ri;
          b.rj[c] = D.r[j];
          b.mi[c] = mi;
          b.mj[c] = D.m[j];
          const Vec3 vj = D.v[j];
          const Vec3 wj = D.w[j];
          b.vix[c] = vi.x, b.viy[c] = vi.y, b.viz[c] = vi.z;
          b.vjx[c] = vj.x, b.vjy[c] = vj.y, b.vjz[c] = vj.z;
          b.wix[c] = wi.x, b.wiy[c] = wi.y, b.wiz[c] = wi.z;
          b.wjx[c] = wj.x, b.wjy[c] = wj.y, b.wjz[c] = wj.z;
          if (D.single == nullptr) {  // one material: every lane holds its coefficients already
            const PairCoefficients& pc = D.mt->pair(D.mat[i], D.mat[j]);
            b.youngs[c] = pc.youngs_eff;
            b.shear[c] = pc.shear_eff;
            b.beta[c] = pc.beta;
            b.mu[c] = pc.friction;
            b.mu_r[c] = pc.rolling_friction;
          }
        }
      }
      for (std::size_t c = b.n; c % 4 != 0; ++c) copy_lane(b, b.n - 1, c);  // padding: finite, ignored
      run_batch(b, kernel, dt);
    }
    for (std::size_t r = 0; r < nrows; ++r) {
      const std::size_t i = rows[r];
      Vec3 fi = start(i);
      Vec3 ti{};
      for (std::uint32_t c = first[r]; c < first[r + 1]; ++c) {
        const Vec3 f{b.fx[c], b.fy[c], b.fz[c]};
        if constexpr (Update) D.xi[entry[c]] = Vec3{b.hx[c], b.hy[c], b.hz[c]};
        fi += f;
        ti += Vec3{b.tix[c], b.tiy[c], b.tiz[c]};
        sink(entry[c], partner[c], -f, Vec3{b.tjx[c], b.tjy[c], b.tjz[c]});
      }
      counts.sphere += first[r + 1] - first[r];
      wall_contacts<Update>(D, law, dt, i, fi, ti, counts);
      finish(i, fi, ti);
    }
    b.n = 0;
    nrows = 0;
  };
  const auto [r0, r1] = my_rows(static_cast<std::size_t>(nn));
  for (std::size_t i = r0; i < r1; ++i) {
    const std::uint32_t k0 = D.start[i];
    const std::uint32_t k1 = D.start[i + 1];
    if (b.n + (k1 - k0) > batch_size || nrows == max_rows) flush();
    if (k1 - k0 > batch_size) {  // a row longer than a batch (a large sphere among small ones)
      scalar_row<Update>(D, law, dt, i, counts, start, sink, no_contact, finish);
      continue;
    }
    first[nrows] = static_cast<std::uint32_t>(b.n);
    rows[nrows++] = static_cast<std::uint32_t>(i);
    // Every entry is written into the next lane, and the lane kept only where the pair touches:
    // no branch per entry (about one in three does not touch, a test the predictor misses). The
    // history is read into the lane and cleared (the flush writes back the touching pairs'), the
    // reaction slot cleared (the flush's sink fills the touching pairs').
    const Vec3 xi = D.x[i];
    const double ri = D.r[i];
    for (std::uint32_t k = k0; k < k1; ++k) {
      const std::uint32_t j = D.nj[k];
      const Vec3 d = xi - D.x[j] - D.shifts[D.image[k]];
      const double dist2 = norm2(d);
      const double rsum = ri + D.r[j];
      const std::size_t c = b.n;
      entry[c] = k;
      partner[c] = j;
      b.dx[c] = d.x;
      b.dy[c] = d.y;
      b.dz[c] = d.z;
      b.dist2[c] = dist2;
      const Vec3 h = D.xi[k];
      b.hx[c] = h.x;
      b.hy[c] = h.y;
      b.hz[c] = h.z;
      if constexpr (Update) D.xi[k] = Vec3{};  // separation clears the history
      no_contact(k, j);
      b.n += static_cast<std::size_t>(touching(dist2, rsum));
    }
  }
  flush();
}

// The rows of a force pass inside its parallel region, batched where the kernel has the law and
// the settings allow (batch), else one pair after the other; no barrier at the end.
template <bool Update, class Law, class Start, class Sink, class Miss, class Finish>
[[gnu::always_inline]] inline void force_rows(const RowData& D, const Law& law, bool batch, double dt, std::int64_t nn,
                                              Counts& counts, Start&& start, Sink&& sink, Miss&& no_contact,
                                              Finish&& finish) {
  {  // this thread's blocks of wall loads start from zero
    const auto [r0, r1] = my_rows(static_cast<std::size_t>(nn));
    const std::size_t walls = D.nplanes + D.ncylinders + D.nmeshes;
    for (std::size_t w = 0; w < walls; ++w)
      for (std::size_t b = r0 / wall_block; b * wall_block < r1; ++b) D.wall_part[w * D.blocks + b] = WallLoad{};
  }
  if constexpr (batch_law_of<Law>::available) {
    if (batch) {
      batched_rows<Update>(D, law, batch_law_of<Law>::of(law), dt, nn, counts, start, sink, no_contact, finish);
      return;
    }
  }
  const auto [r0, r1] = my_rows(static_cast<std::size_t>(nn));
  for (std::size_t i = r0; i < r1; ++i) scalar_row<Update>(D, law, dt, i, counts, start, sink, no_contact, finish);
}

// Each thread's counts into the pass's totals.
inline void add_counts(const Counts& c, std::size_t& sphere, std::size_t& plane, std::size_t& cylinder,
                       std::size_t& mesh) {
  TERRA_OMP(omp atomic)
  sphere += c.sphere;
  TERRA_OMP(omp atomic)
  plane += c.plane;
  TERRA_OMP(omp atomic)
  cylinder += c.cylinder;
  TERRA_OMP(omp atomic)
  mesh += c.mesh;
}

// The last loop of a force pass, inside its parallel region: each sphere's force and torque
// completed by add(j, f, t) (the scheme's reactions, in a fixed order) and, with Kick, the half
// kick of velocity Verlet. Each thread takes the spheres of its own rows (row_range: their data is
// still in its cache); the region's end is the barrier after it.
template <bool Kick, class Add>
[[gnu::always_inline]] inline void complete_and_kick(std::int64_t nn, Vec3* force, Vec3* torque, Vec3* vel, Vec3* omega,
                                                     const double* inv_m, const double* inv_i, double half, Add&& add) {
  const auto [j0, j1] = my_rows(static_cast<std::size_t>(nn));
  for (std::size_t j = j0; j < j1; ++j) {
    Vec3 f = force[j];
    Vec3 t = torque[j];
    add(j, f, t);
    force[j] = f;
    torque[j] = t;
    if constexpr (Kick) {
      vel[j] += (half * inv_m[j]) * f;
      omega[j] += (half * inv_i[j]) * t;
    }
  }
}

}  // namespace

template <class Law>
auto BasicEngine<Law>::row_data() noexcept -> RowData {
  RowData D{};
  D.x = p_.position.data();
  D.v = p_.velocity.data();
  D.w = p_.angular_velocity.data();
  D.r = p_.radius.data();
  D.m = p_.mass.data();
  D.mat = p_.material.data();
  D.start = list_.start.data();
  D.nj = list_.j.data();
  D.image = list_.image.data();
  D.shifts = list_.shifts.data();
  D.xi = xi_.data();
  D.planes = planes_.data();
  D.nplanes = planes_.size();
  D.plane_xi = plane_xi_.data();
  D.cylinders = cylinders_.data();
  D.ncylinders = cylinders_.size();
  D.cyl_xi = cyl_xi_.data();
  D.meshes = meshes_.data();
  D.nmeshes = meshes_.size();
  D.mesh_start = mesh_start_.data();
  D.mesh_cand = mesh_cand_.data();
  D.mesh_slot = mesh_slot_.data();
  D.wall_part = wall_part_.data();
  D.blocks = wall_blocks(p_.size());
  D.wall_hist = wall_hist_.data();
  D.n = p_.size();
  D.single = one_material_ >= 0 ? &materials_.pair(static_cast<MaterialId>(one_material_),
                                                   static_cast<MaterialId>(one_material_))
                               : nullptr;
  D.mt = &materials_;
  return D;
}

template <class Law>
template <bool Update, bool Kick, class L>
[[gnu::flatten]] void BasicEngine<Law>::pass_gather(double dt, double half, const L& law_in) {
  const RowData D = row_data();
  const L law = law_in;
  const Vec3 g = settings_.gravity;
  Vec3* const force = p_.force.data();
  Vec3* const torque = p_.torque.data();
  Vec3* const vel = p_.velocity.data();
  Vec3* const omega = p_.angular_velocity.data();
  const double* const inv_m = p_.inv_mass.data();
  const double* const inv_i = p_.inv_inertia.data();
  Vec3* const fj = fj_.data();
  Vec3* const tj = tj_.data();
  const std::uint32_t* const rstart = list_.rstart.data();
  const std::uint32_t* const rentry = list_.rentry.data();
  Vec3* const racc = racc_.data();
  Vec3* const tacc = tacc_.data();
  const std::uint8_t* const own = own_.data();
  const bool all_owned = all_owned_;
  std::size_t n_sphere = 0;
  std::size_t n_plane = 0;
  std::size_t n_cyl = 0;
  std::size_t n_mesh = 0;
  const auto nn = static_cast<std::int64_t>(D.n);
  // firstprivate: each thread's own copies of what the loops read, in registers (a shared variable
  // of the region lives in memory and is reloaded after every store that might alias it).
  TERRA_OMP(omp parallel num_threads(settings_.threads) firstprivate(D, law, g, force, torque, vel, omega, inv_m, inv_i, \
                                                                     fj, tj, rstart, rentry, racc, tacc, own, all_owned, dt, half, nn))
  {
    // The reactions on j, R_j, are summed from zero in entry order and then added to j's row:
    // straight into racc[j] where every row that names j is one thread's (own_: those rows are
    // walked in order, so the same sums), else through the per-entry slots fj/tj, gathered below.
    // A team smaller than asked for (OMP_DYNAMIC) takes the slots for every j.
    const bool owned = team_size() == static_cast<std::size_t>(settings_.threads);
    const bool all = owned && all_owned;  // every j (one thread): no test per entry
    auto direct = [&](std::uint32_t j) { return all || (owned && own[j] != 0); };
    Counts counts;
    force_rows<Update>(
        D, law, settings_.batch, dt, nn, counts, [&](std::size_t i) { return D.m[i] * g; },
        [&](std::uint32_t k, std::uint32_t j, const Vec3& f, const Vec3& t) {
          if (direct(j)) {
            racc[j] += f;
            tacc[j] += t;
          } else {
            fj[k] = f;
            tj[k] = t;
          }
        },
        [&](std::uint32_t k, std::uint32_t j) {
          if (!direct(j)) {
            fj[k] = Vec3{};
            tj[k] = Vec3{};
          }
        },
        [&](std::size_t i, const Vec3& fi, const Vec3& ti) {
          force[i] = fi;
          torque[i] = ti;
        });
    add_counts(counts, n_sphere, n_plane, n_cyl, n_mesh);
    TERRA_OMP(omp barrier)
    // f_j = (j's row) + R_j, for any thread count the same sums; then the kick.
    complete_and_kick<Kick>(nn, force, torque, vel, omega, inv_m, inv_i, half, [&](std::size_t j, Vec3& f, Vec3& t) {
      Vec3 rf{};
      Vec3 rt{};
      if (direct(static_cast<std::uint32_t>(j))) {
        rf = racc[j];
        rt = tacc[j];
        racc[j] = Vec3{};
        tacc[j] = Vec3{};
      } else {
        for (std::uint32_t r = rstart[j]; r < rstart[j + 1]; ++r) {
          const std::uint32_t k = rentry[r];
          rf += fj[k];
          rt += tj[k];
        }
      }
      f += rf;
      t += rt;
    });
  }
  stats_.sphere_contacts = n_sphere;
  stats_.plane_contacts = n_plane;
  stats_.cylinder_contacts = n_cyl;
  stats_.mesh_contacts = n_mesh;
  sum_wall_loads();
}

template <class Law>
template <bool Update, bool Kick, class L>
[[gnu::flatten]] void BasicEngine<Law>::pass_buffers(double dt, double half, const L& law_in) {
  const RowData D = row_data();
  const L law = law_in;
  const std::size_t n = D.n;
  const auto nt = static_cast<std::size_t>(settings_.threads);
  if (buf_f_.size() != (nt - 1) * n) {
    buf_f_.assign((nt - 1) * n, Vec3{});
    buf_t_.assign((nt - 1) * n, Vec3{});
  }
  const Vec3 g = settings_.gravity;
  Vec3* const force = p_.force.data();
  Vec3* const torque = p_.torque.data();
  Vec3* const vel = p_.velocity.data();
  Vec3* const omega = p_.angular_velocity.data();
  const double* const inv_m = p_.inv_mass.data();
  const double* const inv_i = p_.inv_inertia.data();
  std::size_t n_sphere = 0;
  std::size_t n_plane = 0;
  std::size_t n_cyl = 0;
  std::size_t n_mesh = 0;
  const auto nn = static_cast<std::int64_t>(n);
  TERRA_OMP(omp parallel num_threads(settings_.threads))
  {
    // Thread 0 adds straight into force/torque (which start at gravity), the others into their
    // own arrays (zeroed by their owner).
    const auto t = static_cast<std::size_t>(thread_id());
    Vec3* const bf = t == 0 ? force : buf_f_.data() + (t - 1) * n;
    Vec3* const bt = t == 0 ? torque : buf_t_.data() + (t - 1) * n;
    if (t == 0) {
      for (std::size_t i = 0; i < n; ++i) {
        force[i] = D.m[i] * g;
        torque[i] = Vec3{};
      }
    } else {
      std::fill(bf, bf + n, Vec3{});
      std::fill(bt, bt + n, Vec3{});
    }
    TERRA_OMP(omp barrier)
    Counts counts;
    force_rows<Update>(
        D, law, settings_.batch, dt, nn, counts, [](std::size_t) { return Vec3{}; },
        [&](std::uint32_t, std::uint32_t j, const Vec3& f, const Vec3& tq) {
          bf[j] += f;
          bt[j] += tq;
        },
        [](std::uint32_t, std::uint32_t) {},
        [&](std::size_t i, const Vec3& fi, const Vec3& ti) {
          bf[i] += fi;
          bt[i] += ti;
        });
    add_counts(counts, n_sphere, n_plane, n_cyl, n_mesh);
    TERRA_OMP(omp barrier)
    // Reduce in thread order, then kick.
    complete_and_kick<Kick>(nn, force, torque, vel, omega, inv_m, inv_i, half, [&](std::size_t j, Vec3& f, Vec3& tq) {
      for (std::size_t q = 0; q + 1 < nt; ++q) {
        f += buf_f_[q * n + j];
        tq += buf_t_[q * n + j];
      }
    });
  }
  stats_.sphere_contacts = n_sphere;
  stats_.plane_contacts = n_plane;
  stats_.cylinder_contacts = n_cyl;
  stats_.mesh_contacts = n_mesh;
  sum_wall_loads();
}

template <class Law>
void BasicEngine<Law>::force_pass(bool update, double dt, double half) {
  const bool gather = settings_.scheme == ForceScheme::gather;
  with_concrete_law(law_, [&](const auto& law) {
    if (update) {
      if (gather) pass_gather<true, true>(dt, half, law);
      else pass_buffers<true, true>(dt, half, law);
    } else {
      if (gather) pass_gather<false, false>(0.0, 0.0, law);
      else pass_buffers<false, false>(0.0, 0.0, law);
    }
  });
}

template <class Law>
void BasicEngine<Law>::compute_forces() {
  if (!listed_) rebuild();
  force_pass(false, 0.0, 0.0);
  ready_ = true;
}

template <class Law>
void BasicEngine<Law>::prepare() {
  if (!listed_) rebuild();
  if (!ready_) compute_forces();
}

template <class Law>
void BasicEngine<Law>::step(double dt) {
  if (!(dt > 0.0 && std::isfinite(dt))) raise_field("dt", fmt::format("{}", dt), "must be > 0 (s)");
  prepare();
  ParticleStore& s = p_;
  const double half = 0.5 * dt;
  double moved2 = 0.0;
  double moved_mesh2 = 0.0;  // since the last mesh candidate build
  // The first kick and the drift of sphere i; its squared displacement since the last neighbour build.
  auto drift = [&](std::size_t i) {
    s.velocity[i] += (half * s.inv_mass[i]) * s.force[i];
    s.angular_velocity[i] += (half * s.inv_inertia[i]) * s.torque[i];
    s.position[i] += dt * s.velocity[i];
    return norm2(s.position[i] - x0_[i]);
  };
  // Each thread the spheres of its rows in the force passes (row_range), whose data it holds.
  if (meshes_.empty()) {
    TERRA_OMP(omp parallel num_threads(settings_.threads) reduction(max : moved2))
    {
      const auto [i0, i1] = my_rows(s.size());
      for (std::size_t i = i0; i < i1; ++i) moved2 = std::max(moved2, drift(i));
    }
  } else {
    TERRA_OMP(omp parallel num_threads(settings_.threads) reduction(max : moved2, moved_mesh2))
    {
      const auto [i0, i1] = my_rows(s.size());
      for (std::size_t i = i0; i < i1; ++i) {
        moved2 = std::max(moved2, drift(i));
        moved_mesh2 = std::max(moved_mesh2, norm2(s.position[i] - xm0_[i]));
      }
    }
  }
  // Prescribed wall motion: the walls drift with the spheres (exact for a constant velocity and
  // a constant rotation).
  for (Plane& pl : planes_) pl.point += dt * pl.velocity;
  for (CylinderWall& c : cylinders_) c.point += dt * c.velocity;
  double mesh_moved = 0.0;
  for (detail::MeshState& M : meshes_) {
    M.wall.point += dt * M.wall.velocity;
    const Vec3 turn = dt * M.wall.angular_velocity;
    if (!(turn == Vec3{})) {
      M.wall.rotation = mul(rotation(turn), M.wall.rotation);
      // undo the rounding drift now and then (by step count: a restarted run does the same)
      if (step_count_ % 1024 == 1023) M.wall.rotation = orthonormalized(M.wall.rotation);
      M.turned += norm(turn);
    }
    mesh_moved = std::max(mesh_moved, norm(M.wall.point - M.point_at_build) + M.turned * M.topology.extent);
  }
  const double trigger = 0.5 * settings_.skin;
  if (moved2 > trigger * trigger) rebuild();
  else if (!meshes_.empty() && std::sqrt(moved_mesh2) + mesh_moved > settings_.skin) build_mesh_lists();
  force_pass(true, dt, half);
  time_ += dt;
  ++step_count_;
}

template <class Law>
auto BasicEngine<Law>::neighbor_pairs() const -> std::vector<PairKey> {
  std::vector<PairKey> out;
  if (!listed_) return out;
  out.reserve(list_.entries());
  for (std::size_t i = 0; i + 1 < list_.start.size(); ++i)
    for (std::uint32_t k = list_.start[i]; k < list_.start[i + 1]; ++k) {
      const std::uint32_t a = id_[i];
      const std::uint32_t b = id_[list_.j[k]];
      out.push_back({std::min(a, b), std::max(a, b)});
    }
  std::sort(out.begin(), out.end());
  return out;
}

template <class Law>
auto BasicEngine<Law>::kinetic_energy() const noexcept -> double {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    e += 0.5 * (p_.mass[i] * norm2(p_.velocity[i]) +
                (p_.inv_inertia[i] > 0.0 ? norm2(p_.angular_velocity[i]) / p_.inv_inertia[i] : 0.0));
  return e;
}

template <class Law>
auto BasicEngine<Law>::momentum() const noexcept -> Vec3 {
  Vec3 m{};
  for (std::size_t i = 0; i < p_.size(); ++i) m += p_.mass[i] * p_.velocity[i];
  return m;
}

template <class Law>
auto BasicEngine<Law>::angular_momentum() const noexcept -> Vec3 {
  Vec3 l{};
  for (std::size_t i = 0; i < p_.size(); ++i) {
    l += cross(p_.position[i], p_.mass[i] * p_.velocity[i]);
    if (p_.inv_inertia[i] > 0.0) l += (1.0 / p_.inv_inertia[i]) * p_.angular_velocity[i];
  }
  return l;
}

auto rayleigh_step(const ParticleStore& p, const MaterialTable& mt, double fraction) -> double {
  double t = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Material& m = mt.material(p.material[i]);
    if (m.is_rigid()) continue;
    t = std::min(t, rayleigh_time(p.radius[i], m.density, m.youngs_modulus, m.poisson));
  }
  return fraction * t;
}

template class BasicEngine<HertzMindlinChosen>;
template class BasicEngine<HertzMindlinCdt>;
template class BasicEngine<HertzElastic>;

}  // namespace terra::dem
