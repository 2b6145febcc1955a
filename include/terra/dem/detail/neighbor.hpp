// Internal to terra::dem (detail/: not part of the API a user builds an experiment on; it may
// change without notice).
// terra::dem neighbour search: a linked-cell grid over a box periodic in x and/or y (z is always
// open), particles counting-sorted by cell, and a half Verlet list with a skin (each pair once).
//
// The list stores, per pair, the periodic image of j that i sees (a 1-byte code into a table of
// 9 shifts), fixed between rebuilds: particles are wrapped into the box only when the list is
// rebuilt (the LAMMPS habit), so the shift of a pair stays valid while it is in the list. The
// list also carries its reverse (for each j the entries that name it), which the engine's
// deterministic force gather reads. No physics here: contact.hpp has the laws, engine.cpp the
// loops.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "terra/dem/vec3.hpp"

namespace terra::dem {

/// The simulation box. On a periodic axis the box is [lo, hi); on an open axis lo and hi are
/// ignored (the grid covers wherever the particles are). z is never periodic.
struct Box {
  Vec3 lo;
  Vec3 hi;
  bool periodic_x = false;
  bool periodic_y = false;

  [[nodiscard]] auto length() const noexcept -> Vec3 { return hi - lo; }
};

/// A half neighbour list in compressed rows: the partners of i are j[start[i] .. start[i+1]).
struct NeighborList {
  std::vector<std::uint32_t> start;   ///< n + 1 offsets
  std::vector<std::uint32_t> j;       ///< partner index, one per entry
  std::vector<std::uint8_t> image;    ///< periodic image code of j (into shifts)
  std::vector<std::uint32_t> rstart;  ///< n + 1 offsets of the reverse list
  std::vector<std::uint32_t> rentry;  ///< entries naming j, for j in rstart order, increasing
  std::array<Vec3, 9> shifts{};       ///< image code -> offset added to x_j

  [[nodiscard]] auto entries() const noexcept -> std::size_t { return j.size(); }
  /// Offset of image code c: code = 3 (sx + 1) + (sy + 1), offset (sx Lx, sy Ly, 0).
  static constexpr auto code(int sx, int sy) noexcept -> std::uint8_t {
    return static_cast<std::uint8_t>(3 * (sx + 1) + (sy + 1));
  }
};

/// Linked cells: the grid of the last build and each particle's cell. Reused between builds (no
/// allocation once the sizes have been reached).
class CellGrid {
 public:
  /// Wrap positions into the box on its periodic axes (in place).
  static void wrap(const Box& box, std::span<Vec3> x) noexcept;

  /// Bin the particles into cells of edge >= cutoff and give the permutation that sorts them
  /// by cell (order[new] = old), stable within a cell. Throws terra::error(bad_input) when a
  /// periodic length is below 3 cutoffs (the 27-cell stencil would see one cell twice).
  void bin(const Box& box, std::span<const Vec3> x, double cutoff);
  [[nodiscard]] auto order() const noexcept -> std::span<const std::uint32_t> { return order_; }

  /// The half list of pairs closer than r_i + r_j + skin, for particles already in cell order
  /// (the positions bin() was given, permuted by order()). Reverse list included.
  void build(const Box& box, std::span<const Vec3> x, std::span<const double> radius, double skin,
             NeighborList& out) const;

  [[nodiscard]] auto cells() const noexcept -> std::array<int, 3> { return dims_; }

 private:
  std::array<int, 3> dims_{1, 1, 1};
  std::array<double, 3> lo_{};
  std::array<double, 3> inv_edge_{};
  std::vector<std::uint32_t> cell_of_;     // per particle (in input order), then reused
  std::vector<std::uint32_t> cell_start_;  // per cell + 1, particles in sorted order
  std::vector<std::uint32_t> order_;
  mutable std::vector<std::uint32_t> scratch_;  // fill pointers of the counting sorts
};

}  // namespace terra::dem
