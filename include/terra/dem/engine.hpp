// terra::dem::BasicEngine — many spheres: linked cells with a skin (neighbor.hpp), spatially
// sorted storage, periodic x/y, rigid planes (a frictional floor), gravity, velocity Verlet, and
// the contact loop over the half neighbour list, OpenMP-parallel.
//
// Physics stays in contact.hpp (the law is a template argument, called directly: no virtual call
// per contact); this class only sequences neighbour search, the force pass and the integrator.
//
// Force pass. Each pair is evaluated once (Newton's third law). Two schemes for the writes to j,
// measured against each other on the settled bed (`terra dem bench --scheme`):
//  - gather (default): j's force is its own row's sum plus R_j, the sum of its reactions from
//    zero in list-entry order. Where every entry naming j lies in one thread's rows (most spheres;
//    all of them on one thread) the pass adds the reactions straight into a per-sphere sum, in
//    that order; elsewhere (thread boundaries, periodic images) it stores each in the entry's slot
//    and a second pass over j adds them through the reverse list. Every sum has a fixed order, so
//    the forces are bit-identical for any thread count; no atomics, no per-thread arrays.
//  - buffers: each thread adds into its own force/torque arrays (LAMMPS OPENMP habit), reduced in
//    thread order after the pass; equal across thread counts only to rounding.
// The final half kick of velocity Verlet is fused into the last pass, the first kick and the drift
// into one loop that also finds the largest displacement since the last neighbour build.
//
// Contact history. Per list entry while the list lives; when the list is rebuilt (any particle
// moved more than skin/2 since the last build) the nonzero histories are carried through the
// re-sort by stable particle id (id_i, id_j): a pair found the other way round gets −δ_τ. A
// contact never leaves the list while it touches, so nothing is lost. Wall contacts (planes and
// cylinders, walls.hpp) keep one history per (wall, particle), permuted with the particles.
//
// Walls. Planes, finite cylinders (tubes) and triangle meshes (STL; mesh.hpp) are rigid, of
// infinite radius and mass for the law; each may translate at a prescribed velocity
// (set_plane_velocity, set_cylinder_velocity), a mesh also turn (set_mesh_motion): its reference
// point advances by v dt in the drift of every step, and the wall's velocity at the contact point
// enters the contact's relative velocity. Every wall's load (sum of the contact forces on it and
// their moment about its reference point) is summed by the force pass in particle-index order per
// block of 256 rows (a thread's rows are whole blocks), then the blocks in order: the same for any
// thread count. Read with plane_load / cylinder_load / mesh_load.
//
// Meshes. Each mesh keeps a uniform grid of its triangles in its body frame (built once per
// largest sphere radius), and the engine a candidate list of (sphere, triangle) pairs closer than
// r + skin, rebuilt with the neighbour list and whenever the largest sphere displacement since
// the last build plus the largest displacement of a mesh point (translation + angle × extent)
// exceeds the skin. A sphere keeps up to mesh_slots contacts with meshes; each carries its
// tangential history keyed by the contact point in the mesh's body frame (matched within r/2
// from step to step), so a contact sliding from one triangle to the next keeps its history.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "terra/dem/contact.hpp"
#include "terra/dem/history.hpp"
#include "terra/dem/material.hpp"
#include "terra/dem/mesh.hpp"
#include "terra/dem/detail/neighbor.hpp"
#include "terra/dem/particle.hpp"
#include "terra/dem/walls.hpp"

namespace terra::dem {

enum class ForceScheme { gather, buffers };

/// Contacts a sphere may have with meshes at once (more are ignored and counted).
inline constexpr std::size_t mesh_slots = 4;

namespace detail {
struct RowData;  // raw views of the arrays the contact loop reads (engine.cpp)

/// A mesh in the engine: its wall, its topology (body frame) and its triangle grid.
struct MeshState {
  MeshWall wall;
  MeshTopology topology;
  // the body-frame grid: each cell lists the triangles within `reach` of it
  Vec3 lo;
  double cell = 0.0;
  double reach = 0.0;
  std::array<std::int64_t, 3> dims{};
  std::vector<std::uint32_t> cell_start;
  std::vector<std::uint32_t> cell_tri;
  // motion since the last candidate build
  Vec3 point_at_build;
  double turned = 0.0;  ///< rad (an upper bound: the sum of |ω| dt)
};
struct MeshCandidate {
  std::uint32_t mesh;
  std::uint32_t tri;
};
/// One mesh contact of a sphere: the contact point in the mesh's body frame and δ_τ.
struct MeshSlot {
  Vec3 point;
  Vec3 xi;
  std::uint32_t mesh = 0xffffffffU;  ///< none
};
}  // namespace detail

struct EngineSettings {
  Box box;                    ///< periodic in x and/or y; z open
  Vec3 gravity;               ///< m/s²
  double skin = 0.0;          ///< Verlet skin, m (> 0)
  int threads = 1;            ///< OpenMP threads (1 without OpenMP)
  ForceScheme scheme = ForceScheme::gather;
  /// The sphere–sphere pairs of the Hertz–Mindlin laws computed in batches, eight at a time with
  /// AVX-512F or four with AVX2 where the CPU has them (src/dem/contact_batch.hpp); false: one pair
  /// after the other. The results are the same to the bit either way (the batch kernel is the
  /// scalar law lane by lane).
  bool batch = true;
};

/// Counts of the last force pass and of the neighbour builds so far.
struct EngineStats {
  std::size_t sphere_contacts = 0;  ///< touching sphere–sphere pairs
  std::size_t plane_contacts = 0;   ///< touching sphere–plane pairs
  std::size_t cylinder_contacts = 0;  ///< touching sphere–cylinder pairs
  std::size_t mesh_contacts = 0;    ///< sphere–mesh contacts (a sphere may have several)
  std::size_t mesh_candidates = 0;  ///< (sphere, triangle) pairs within r + skin
  std::size_t mesh_rebuilds = 0;    ///< mesh candidate builds
  std::size_t list_entries = 0;     ///< half-list pairs (within r_i + r_j + skin)
  std::size_t rebuilds = 0;         ///< neighbour builds (the first included)
};

template <class Law>
class BasicEngine {
 public:
  /// Throws terra::error(bad_input) for skin <= 0, threads < 1, non-finite gravity.
  BasicEngine(MaterialTable materials, const EngineSettings& settings, Law law = {});

  /// Add a solid sphere with a stable id (unique, < 2^31; the contact-history key); returns its
  /// current index (indices change whenever the particles are re-sorted; ids do not).
  auto add_sphere(std::uint32_t id, const Vec3& x, double radius, MaterialId m, const Vec3& v = {},
                  const Vec3& w = {}) -> std::size_t;
  /// Add an infinite rigid plane through point with the given normal (spheres on its + side).
  auto add_plane(const Vec3& point, const Vec3& normal, MaterialId m) -> std::size_t;
  /// Add a finite cylinder wall (walls.hpp; the axis is normalised). Throws terra::error(bad_input)
  /// for radius or length <= 0, a zero axis, an unknown material, a non-finite velocity.
  auto add_cylinder(const CylinderWall& c) -> std::size_t;
  /// Add a rigid triangle mesh (given in world coordinates at its present pose) with its
  /// reference point (the centre of rotation and of the monitor's moment). Throws
  /// terra::error(bad_input) for an unknown material, a non-finite point, an empty or degenerate
  /// mesh (`name`, the file, named in the message).
  auto add_mesh(const TriangleMesh& mesh, const Vec3& point, MaterialId m, bool one_sided = false,
                std::string_view name = "mesh") -> std::size_t;
  /// Prescribed motion of a mesh from now on: translation v (m/s) of its point, rotation ω (rad/s,
  /// world frame) about it.
  void set_mesh_motion(std::size_t mesh, const Vec3& v, const Vec3& omega);
  /// The same for a motion updated every step (a servo, a ramp), keeping the forces at t, which
  /// were computed with the motion before: the new velocity enters the contacts from the next force
  /// pass, as under LIGGGHTS' fix move/mesh. set_mesh_motion recomputes them before the next step
  /// (a whole force pass more).
  void steer_mesh(std::size_t mesh, const Vec3& v, const Vec3& omega);
  /// Prescribed translation of a wall (m/s): its point moves by v dt per step from now on.
  void set_plane_velocity(std::size_t plane, const Vec3& v);
  void set_cylinder_velocity(std::size_t cylinder, const Vec3& v);
  void set_threads(int threads);

  /// Build the neighbour list and evaluate the forces at t (no history advance); step() does
  /// this itself on its first call.
  void prepare();
  /// One velocity-Verlet step of dt (the LAMMPS fix nve/sphere sequence).
  void step(double dt);
  /// Evaluate gravity and contact forces at the current state without advancing the histories.
  void compute_forces();
  /// Wrap, re-sort by cell, rebuild the neighbour list, carry the histories.
  void rebuild();

  /// Write positions, velocities, angular velocities, forces, torques and contact histories
  /// (binary, atomically: a temporary file then rename). Re-neighbours first, so that a run
  /// restarted from the file continues bit for bit. Throws terra::error(io).
  void save_checkpoint(const std::string& path);
  /// Replace the particles and histories by a checkpoint's (same materials and planes).
  /// Throws terra::error(io) for an unreadable or malformed file, bad_input for a mismatch.
  void load_checkpoint(const std::string& path);

  [[nodiscard]] auto particles() const noexcept -> const ParticleStore& { return p_; }
  [[nodiscard]] auto ids() const noexcept -> std::span<const std::uint32_t> { return id_; }
  /// Current index of a particle id.
  [[nodiscard]] auto index_of(std::uint32_t id) const -> std::size_t { return index_of_.at(id); }
  [[nodiscard]] auto planes() const noexcept -> std::span<const Plane> { return planes_; }
  [[nodiscard]] auto cylinders() const noexcept -> std::span<const CylinderWall> { return cylinders_; }
  /// The load on a wall from the last force pass (step, prepare or compute_forces).
  [[nodiscard]] auto plane_load(std::size_t plane) const -> const WallLoad& { return plane_load_.at(plane); }
  [[nodiscard]] auto cylinder_load(std::size_t cylinder) const -> const WallLoad& {
    return cylinder_load_.at(cylinder);
  }
  [[nodiscard]] auto mesh(std::size_t m) const -> const MeshWall& { return meshes_.at(m).wall; }
  [[nodiscard]] auto mesh_load(std::size_t m) const -> const WallLoad& { return mesh_load_.at(m); }
  [[nodiscard]] auto settings() const noexcept -> const EngineSettings& { return settings_; }
  [[nodiscard]] auto materials() const noexcept -> const MaterialTable& { return materials_; }
  /// Change a pair's contact properties between steps (a preparation protocol: a column filled
  /// with one friction and tested with another); every contact uses them from the next step on.
  void set_pair(MaterialId a, MaterialId b, const PairProperties& p) { materials_.set_pair(a, b, p); }
  [[nodiscard]] auto stats() const noexcept -> const EngineStats& { return stats_; }
  [[nodiscard]] auto time() const noexcept -> double { return time_; }
  [[nodiscard]] auto steps() const noexcept -> std::uint64_t { return step_count_; }
  [[nodiscard]] auto size() const noexcept -> std::size_t { return p_.size(); }
  /// The half list's pairs as sorted (lo id, hi id) keys (tests).
  [[nodiscard]] auto neighbor_pairs() const -> std::vector<PairKey>;
  /// Σ ½ m v² + ½ I ω², J.
  [[nodiscard]] auto kinetic_energy() const noexcept -> double;
  /// Σ m v, kg m/s.
  [[nodiscard]] auto momentum() const noexcept -> Vec3;
  /// Σ (x × m v + I ω) about the origin (unwrapped positions; open boxes only), kg m²/s.
  [[nodiscard]] auto angular_momentum() const noexcept -> Vec3;

 private:
  struct Carried {
    std::uint32_t a = 0;
    std::uint32_t b = 0;
    Vec3 xi;  ///< δ_τ of the contact seen from a
  };
  auto row_data() noexcept -> detail::RowData;
  // own_ for the list and the thread count (after every rebuild and set_threads)
  void mark_owned_reactions();
  // L: the concrete law of the pass (with_concrete_law: a chosen law's pass is compiled per choice)
  template <bool Update, bool Kick, class L>
  void pass_gather(double dt, double half, const L& law_in);
  template <bool Update, bool Kick, class L>
  void pass_buffers(double dt, double half, const L& law_in);
  void force_pass(bool update, double dt, double half);
  void collect_histories();
  void sum_wall_loads();
  void size_wall_arrays();
  void mark_wall_histories();
  void build_mesh_lists();
  [[nodiscard]] auto wall_count() const noexcept -> std::size_t {
    return planes_.size() + cylinders_.size() + meshes_.size();
  }

  MaterialTable materials_;
  EngineSettings settings_;
  Law law_;
  ParticleStore p_;
  std::vector<std::uint32_t> id_;
  std::vector<std::uint32_t> index_of_;  // id -> index (dense; unused ids hold UINT32_MAX)
  std::vector<Vec3> x0_;                 // positions at the last neighbour build
  std::vector<Plane> planes_;
  std::vector<Vec3> plane_xi_;           // [plane * n + i]
  std::vector<CylinderWall> cylinders_;
  std::vector<Vec3> cyl_xi_;             // [cylinder * n + i]
  std::vector<detail::MeshState> meshes_;
  std::vector<std::uint32_t> mesh_start_;      // per sphere: start of its candidates (CSR)
  std::vector<detail::MeshCandidate> mesh_cand_;
  std::vector<detail::MeshSlot> mesh_slot_;    // [i * mesh_slots + s]: contacts and histories
  std::vector<Vec3> xm0_;                      // positions at the last mesh candidate build
  std::vector<WallLoad> mesh_load_;
  std::vector<WallLoad> wall_part_;      // [wall * blocks + block]: each block of rows' load on each wall
  std::vector<std::uint8_t> wall_hist_;   // [(planes + cylinders) * n + i]: 0 where that wall's δ_τ is +0
  std::vector<WallLoad> plane_load_;
  std::vector<WallLoad> cylinder_load_;
  CellGrid grid_;
  NeighborList list_;
  std::vector<Vec3> xi_;                 // per list entry: δ_τ
  std::vector<Vec3> fj_;                 // per list entry: force on j (gather scheme)
  std::vector<Vec3> tj_;                 // per list entry: torque on j
  std::vector<std::uint8_t> own_;        // per particle: its reactions all come from one thread's rows
  bool all_owned_ = true;                // every own_ is 1 (one thread)
  int one_material_ = -1;                // the material of every sphere, or -1 (rebuild)
  std::vector<Vec3> racc_;               // per particle: those reactions' force sum (gather scheme)
  std::vector<Vec3> tacc_;               // and torque sum
  std::vector<Vec3> buf_f_;              // per thread × particle (buffers scheme)
  std::vector<Vec3> buf_t_;
  std::vector<Carried> carried_;
  std::vector<Vec3> scratch3_;
  std::vector<double> scratch1_;
  std::vector<MaterialId> scratch_material_;
  std::vector<std::uint32_t> scratch_id_;
  EngineStats stats_;
  double time_ = 0.0;
  std::uint64_t step_count_ = 0;
  bool listed_ = false;  // list_ matches the current particles
  bool ready_ = false;   // list built and forces at t valid
};

/// The paper's model on many spheres, with the contact law's choices made per run (chosen_contact;
/// the paper's by default).
using Engine = BasicEngine<HertzMindlinChosen>;
/// The engine is compiled for these laws (engine.cpp); another law needs its own instantiation.
extern template class BasicEngine<HertzMindlinChosen>;
extern template class BasicEngine<HertzMindlinCdt>;
extern template class BasicEngine<HertzElastic>;

/// The Rayleigh rule for the time step: fraction × the smallest Rayleigh time of any sphere
/// (integrator.hpp's rayleigh_fraction is EDEM's usual 0.2).
auto rayleigh_step(const ParticleStore& p, const MaterialTable& mt, double fraction) -> double;

}  // namespace terra::dem
