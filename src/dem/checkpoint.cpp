// The engine's binary checkpoints (engine.hpp: save_checkpoint, load_checkpoint): the state of
// every sphere, wall and contact history, written durably and read back with every count and
// value checked against the engine and the file's size before anything is allocated.
#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "terra/core/error.hpp"
#include "terra/dem/engine.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::dem {

namespace {

// Binary checkpoint I/O (native byte order; the file says which it was written with).
constexpr char checkpoint_magic[8] = {'T', 'E', 'R', 'R', 'A', 'D', 'E', 'M'};
// Version 2 adds the cylinders and the walls' current positions and velocities (walls move);
// version 3 the meshes' poses and motions and the spheres' mesh contacts. Versions 1 (planes
// only, at rest) and 2 are still read.
constexpr std::uint32_t checkpoint_version = 3;
constexpr std::uint32_t endian_mark = 0x01020304u;

template <class T>
void put(std::ofstream& f, const T& v) {
  f.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_all(std::ofstream& f, const std::vector<T>& v) {
  f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void get(std::ifstream& f, T& v, const std::string& path) {
  if (!f.read(reinterpret_cast<char*>(&v), sizeof(T))) raise(errc::io, fmt::format("{}: truncated DEM checkpoint", path));
}
template <class T>
void get_all(std::ifstream& f, std::vector<T>& v, std::size_t n, const std::string& path) {
  v.resize(n);
  if (!f.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T))))
    raise(errc::io, fmt::format("{}: truncated DEM checkpoint", path));
}

}  // namespace

template <class Law>
void BasicEngine<Law>::save_checkpoint(const std::string& path) {
  prepare();
  rebuild();  // the restarted run re-neighbours on load; do the same here so both continue alike
  collect_histories();
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) raise(errc::io, fmt::format("{}: cannot write DEM checkpoint", tmp));
    f.write(checkpoint_magic, sizeof checkpoint_magic);
    put(f, checkpoint_version);
    put(f, endian_mark);
    put(f, static_cast<std::uint64_t>(p_.size()));
    put(f, static_cast<std::uint64_t>(planes_.size()));
    put(f, static_cast<std::uint64_t>(carried_.size()));
    put(f, static_cast<std::uint64_t>(cylinders_.size()));
    for (const Plane& pl : planes_) {
      put(f, pl.point);
      put(f, pl.velocity);
    }
    for (const CylinderWall& c : cylinders_) {
      put(f, c.point);
      put(f, c.velocity);
    }
    put(f, static_cast<std::uint64_t>(meshes_.size()));
    for (const detail::MeshState& M : meshes_) {
      put(f, static_cast<std::uint64_t>(M.topology.triangles.size()));
      put(f, M.wall.point);
      put(f, M.wall.rotation);
      put(f, M.wall.velocity);
      put(f, M.wall.angular_velocity);
    }
    put(f, time_);
    put(f, step_count_);
    put_all(f, id_);
    put_all(f, p_.material);
    put_all(f, p_.radius);
    put_all(f, p_.position);
    put_all(f, p_.velocity);
    put_all(f, p_.angular_velocity);
    put_all(f, p_.force);
    put_all(f, p_.torque);
    put_all(f, plane_xi_);
    put_all(f, cyl_xi_);
    for (const detail::MeshSlot& m : mesh_slot_) {  // field by field: no padding bytes in the file
      put(f, m.point);
      put(f, m.xi);
      put(f, m.mesh);
    }
    for (const Carried& c : carried_) {
      put(f, c.a);
      put(f, c.b);
      put(f, c.xi);
    }
    f.flush();
    if (!f) raise(errc::io, fmt::format("{}: write failed", tmp));
  }
  carried_.clear();
  runtime::commit_durably(tmp, path);
}

template <class Law>
void BasicEngine<Law>::load_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) raise(errc::io, fmt::format("{}: cannot open DEM checkpoint", path));
  char magic[8] = {};
  if (!f.read(magic, sizeof magic) || std::memcmp(magic, checkpoint_magic, sizeof magic) != 0)
    raise(errc::io, fmt::format("{}: not a terra DEM checkpoint", path));
  std::uint32_t version = 0;
  std::uint32_t endian = 0;
  std::uint64_t n = 0;
  std::uint64_t nplanes = 0;
  std::uint64_t ncarried = 0;
  get(f, version, path);
  get(f, endian, path);
  if (version < 1 || version > checkpoint_version)
    raise(errc::io, fmt::format("{}: checkpoint version {} (this build reads 1 to {})", path, version, checkpoint_version));
  if (endian != endian_mark) raise(errc::io, fmt::format("{}: checkpoint written with another byte order", path));
  get(f, n, path);
  get(f, nplanes, path);
  get(f, ncarried, path);
  if (nplanes != planes_.size())
    raise_field("checkpoint planes", fmt::format("{}", nplanes), fmt::format("must equal the engine's {}", planes_.size()), path);
  std::uint64_t ncyl = 0;
  if (version >= 2) {
    get(f, ncyl, path);
    if (ncyl != cylinders_.size())
      raise_field("checkpoint cylinders", fmt::format("{}", ncyl), fmt::format("must equal the engine's {}", cylinders_.size()), path);
    for (Plane& pl : planes_) {
      get(f, pl.point, path);
      get(f, pl.velocity, path);
    }
    for (CylinderWall& c : cylinders_) {
      get(f, c.point, path);
      get(f, c.velocity, path);
    }
  } else if (!cylinders_.empty()) {
    raise_field("checkpoint cylinders", "0 (version 1 file)", fmt::format("must equal the engine's {}", cylinders_.size()), path);
  }
  std::uint64_t nmesh = 0;
  if (version >= 3) get(f, nmesh, path);
  if (nmesh != meshes_.size())
    raise_field("checkpoint meshes", fmt::format("{}", nmesh), fmt::format("must equal the engine's {}", meshes_.size()), path);
  for (detail::MeshState& M : meshes_) {
    std::uint64_t ntri = 0;
    get(f, ntri, path);
    if (ntri != M.topology.triangles.size())
      raise_field("checkpoint mesh triangles", fmt::format("{}", ntri),
                  fmt::format("must equal the engine's mesh's {}", M.topology.triangles.size()), path);
    get(f, M.wall.point, path);
    get(f, M.wall.rotation, path);
    get(f, M.wall.velocity, path);
    get(f, M.wall.angular_velocity, path);
  }
  if (n > 0x80000000ull || ncarried > 64 * n + 64) raise(errc::io, fmt::format("{}: implausible checkpoint sizes", path));
  {
    // What the header announces must fit in what is left of the file (before anything is allocated).
    const std::streampos here = f.tellg();
    f.seekg(0, std::ios::end);
    const auto left = static_cast<std::uint64_t>(f.tellg() - here);
    f.seekg(here);
    // id, material, radius, then position, velocity, spin, force, torque; the wall histories
    const std::uint64_t per_sphere = 4 + sizeof(MaterialId) + 8 + 5 * sizeof(Vec3) + (nplanes + ncyl) * sizeof(Vec3) +
                                     (nmesh > 0 ? mesh_slots * (2 * sizeof(Vec3) + 4) : 0);
    const std::uint64_t need = 16 + n * per_sphere + ncarried * (8 + sizeof(Vec3));
    if (need > left)
      raise(errc::io, fmt::format("{}: truncated DEM checkpoint (the header announces {} spheres and {} contacts: {} bytes; "
                                  "the file holds {})",
                                  path, n, ncarried, need, left));
  }
  ParticleStore q;
  std::vector<std::uint32_t> ids;
  get(f, time_, path);
  get(f, step_count_, path);
  get_all(f, ids, n, path);
  get_all(f, q.material, n, path);
  get_all(f, q.radius, n, path);
  get_all(f, q.position, n, path);
  get_all(f, q.velocity, n, path);
  get_all(f, q.angular_velocity, n, path);
  get_all(f, q.force, n, path);
  get_all(f, q.torque, n, path);
  get_all(f, plane_xi_, n * nplanes, path);
  get_all(f, cyl_xi_, n * ncyl, path);
  std::vector<detail::MeshSlot> mesh_slot(nmesh > 0 ? n * mesh_slots : 0);
  for (detail::MeshSlot& m : mesh_slot) {
    get(f, m.point, path);
    get(f, m.xi, path);
    get(f, m.mesh, path);
    if (m.mesh != 0xffffffffU && m.mesh >= nmesh)
      raise_field("checkpoint mesh contact", fmt::format("{}", m.mesh), fmt::format("must name one of {} meshes", nmesh), path);
  }
  carried_.resize(ncarried);
  for (Carried& c : carried_) {
    get(f, c.a, path);
    get(f, c.b, path);
    get(f, c.xi, path);
  }
  // Rebuild the store: masses and inertias from radius and density, as add_sphere makes them.
  listed_ = false;  // add_sphere must not collect from the old list
  list_ = NeighborList{};
  p_ = ParticleStore{};
  id_.clear();
  index_of_.clear();
  std::vector<Vec3> plane_xi = std::move(plane_xi_);
  std::vector<Vec3> cyl_xi = std::move(cyl_xi_);
  auto finite = [](const Vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); };
  if (!std::isfinite(time_)) raise_field("checkpoint time", fmt::format("{}", time_), "must be finite (s)", path);
  for (const Plane& pl : planes_)
    if (!finite(pl.point) || !finite(pl.velocity)) raise_field("checkpoint plane", "not finite", "point and velocity must be finite", path);
  for (const CylinderWall& c : cylinders_)
    if (!finite(c.point) || !finite(c.velocity))
      raise_field("checkpoint cylinder", "not finite", "point and velocity must be finite", path);
  for (const detail::MeshState& M : meshes_) {
    const MeshWall& w = M.wall;
    if (!finite(w.point) || !finite(w.velocity) || !finite(w.angular_velocity) || !finite(w.rotation.r0) ||
        !finite(w.rotation.r1) || !finite(w.rotation.r2))
      raise_field("checkpoint mesh", "not finite", "pose and motion must be finite", path);
  }
  // Ids index a dense table: bound them by the count (a writer numbers its spheres densely).
  const std::uint64_t id_limit = 16 * n + (1U << 20);
  for (std::size_t i = 0; i < n; ++i) {
    if (q.material[i] >= materials_.size())
      raise_field("checkpoint material", fmt::format("{}", q.material[i]), "must name a material of the table", path);
    if (ids[i] >= id_limit)
      raise_field("checkpoint sphere id", fmt::format("{}", ids[i]), fmt::format("must be < 16 N + 2^20 = {}", id_limit), path);
    if (!finite(q.force[i]) || !finite(q.torque[i]))
      raise_field("checkpoint force", fmt::format("sphere id {}", ids[i]), "force and torque must be finite", path);
    try {
      add_sphere(ids[i], q.position[i], q.radius[i], q.material[i], q.velocity[i], q.angular_velocity[i]);
    } catch (const error& e) {
      raise(e.code(), fmt::format("{}: checkpoint sphere id {}: {}", path, ids[i], e.what()));
    }
  }
  p_.force = std::move(q.force);
  p_.torque = std::move(q.torque);
  plane_xi_ = std::move(plane_xi);
  cyl_xi_ = std::move(cyl_xi);
  mesh_slot_ = std::move(mesh_slot);
  // The wall loads of the saved state: recomputed (no history advance), then the file's forces
  // are put back (they are the ones the run that wrote it had). A state the neighbour search
  // refuses (spheres too big for the periodic box) is refused naming the file.
  auto naming_the_file = [&](auto&& step) {
    try {
      step();
    } catch (const error& e) {
      raise(e.code(), fmt::format("{}: checkpoint state: {}", path, e.what()));
    }
  };
  naming_the_file([&] { rebuild(); });  // uses carried_; re-sorts the particles
  std::vector<Vec3> saved_f = p_.force;
  std::vector<Vec3> saved_t = p_.torque;
  naming_the_file([&] { compute_forces(); });
  // A state of finite but absurd numbers (positions of 1e300 m) can still give non-finite forces.
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (!finite(p_.force[i]) || !finite(p_.torque[i]))
      raise_field("checkpoint state", fmt::format("sphere id {}", id_[i]), "must give finite contact forces", path);
  for (const auto* loads : {&plane_load_, &cylinder_load_, &mesh_load_})
    for (const WallLoad& l : *loads)
      if (!finite(l.force) || !finite(l.torque))
        raise_field("checkpoint state", "a wall load", "must give finite contact forces", path);
  p_.force = std::move(saved_f);
  p_.torque = std::move(saved_t);
  ready_ = true;  // the forces at t came with the file
}

template void BasicEngine<HertzMindlinChosen>::save_checkpoint(const std::string& path);
template void BasicEngine<HertzMindlinChosen>::load_checkpoint(const std::string& path);

}  // namespace terra::dem
