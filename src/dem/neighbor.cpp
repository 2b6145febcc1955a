// Linked cells and the half Verlet list (see neighbor.hpp).
#include "terra/dem/detail/neighbor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "terra/core/error.hpp"

namespace terra::dem {

namespace {

auto axis(const Vec3& v, int a) noexcept -> double { return a == 0 ? v.x : (a == 1 ? v.y : v.z); }
// The cells' order, slowest axis first: y, then x, then z fastest. A bed is thin in z, so a cell's
// 26 neighbours lie within about two rows of x-columns of it in memory, however wide the bed is
// (x fastest put the z-neighbours a whole x-y layer away: out of the cache on a wide bed).
constexpr std::array<int, 3> cell_axes{1, 0, 2};

}  // namespace

void CellGrid::wrap(const Box& box, std::span<Vec3> x) noexcept {
  const Vec3 len = box.length();
  auto wrap1 = [](double& c, double lo, double hi, double l) {
    if (c >= lo && c < hi) return;
    const double k = std::floor((c - lo) / l);
    if (std::isfinite(k)) {
      c -= l * k;
    } else {  // |c| near the largest double: (c - lo) / l overflows, fmod stays exact and finite
      double r = std::fmod(std::fmod(c, l) - std::fmod(lo, l), l);
      if (r < 0.0) r += l;
      c = lo + r;
    }
    if (c >= hi) c -= l;  // rounding at the top edge
    if (!(c >= lo && c < hi)) c = lo;
  };
  for (Vec3& p : x) {
    if (box.periodic_x) wrap1(p.x, box.lo.x, box.hi.x, len.x);
    if (box.periodic_y) wrap1(p.y, box.lo.y, box.hi.y, len.y);
  }
}

void CellGrid::bin(const Box& box, std::span<const Vec3> x, double cutoff) {
  const std::size_t n = x.size();
  if (!(cutoff > 0.0 && std::isfinite(cutoff))) raise_field("cell cutoff", fmt::format("{}", cutoff), "must be > 0 (m)");
  const bool periodic[3] = {box.periodic_x, box.periodic_y, false};
  std::array<double, 3> edge{};
  std::array<double, 3> extent{};
  for (int a = 0; a < 3; ++a) {
    if (periodic[a]) {
      const double l = axis(box.hi, a) - axis(box.lo, a);
      const double cells = std::floor(l / cutoff);
      if (!(cells >= 3.0))
        raise_field(a == 0 ? "box x length" : "box y length", fmt::format("{}", l),
                    fmt::format("a periodic length must be >= 3 cell cutoffs (3 x {} m)", cutoff));
      lo_[a] = axis(box.lo, a);
      dims_[a] = static_cast<int>(std::min(cells, 1e6));
      edge[a] = l / dims_[a];
    } else {
      double mn = std::numeric_limits<double>::infinity();
      double mx = -mn;
      for (const Vec3& p : x) {
        mn = std::min(mn, axis(p, a));
        mx = std::max(mx, axis(p, a));
      }
      if (n == 0) mn = mx = 0.0;
      lo_[a] = mn;
      extent[a] = mx - mn;
      edge[a] = cutoff;
    }
  }
  // Open axes: as many cells as the extent needs, but never far more cells than particles (a
  // particle thrown far away must not make a huge empty grid): widen open cells until it fits.
  const double limit = std::max(64.0, 2.0 * static_cast<double>(n));
  for (;;) {
    double total = 1.0;
    bool widen = false;
    for (int a = 0; a < 3; ++a) {
      if (!periodic[a]) {
        dims_[a] = static_cast<int>(std::min(std::floor(extent[a] / edge[a]) + 1.0, 1e6));
        widen = widen || dims_[a] > 1;
      }
      total *= dims_[a];
    }
    if (total <= limit || !widen) break;
    for (int a = 0; a < 3; ++a)
      if (!periodic[a]) edge[a] *= 2.0;
  }
  for (int a = 0; a < 3; ++a) inv_edge_[a] = 1.0 / edge[a];

  const std::size_t ncell = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t c = 0;
    for (const int a : cell_axes) {
      const double f = std::floor((axis(x[i], a) - lo_[a]) * inv_edge_[a]);
      const int k = static_cast<int>(std::clamp(f, 0.0, static_cast<double>(dims_[a] - 1)));
      c = c * static_cast<std::size_t>(dims_[a]) + static_cast<std::size_t>(k);
    }
    cell_of_[i] = static_cast<std::uint32_t>(c);
  }
  // Counting sort by cell (z fastest, then x, then y: cell_axes): stable.
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(n);
  {
    std::vector<std::uint32_t>& fill = scratch_;
    fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }
}

void CellGrid::build(const Box& box, std::span<const Vec3> x, std::span<const double> radius, double skin,
                     NeighborList& out) const {
  const std::size_t n = x.size();
  const Vec3 len = box.length();
  for (int sx = -1; sx <= 1; ++sx)
    for (int sy = -1; sy <= 1; ++sy)
      out.shifts[NeighborList::code(sx, sy)] = {box.periodic_x ? sx * len.x : 0.0, box.periodic_y ? sy * len.y : 0.0,
                                               0.0};
  out.start.resize(n + 1);
  out.j.clear();
  out.image.clear();
  const int nx = dims_[0];
  const int ny = dims_[1];
  const int nz = dims_[2];
  const bool px = box.periodic_x;
  const bool py = box.periodic_y;

  // The 13 forward cells of the half stencil: (dy, dx, dz) lexicographically after (0, 0, 0), the
  // cells' own order (cell_axes), so that every partner j of i comes after it.
  struct Offset {
    int dx, dy, dz;
  };
  std::array<Offset, 13> stencil{};
  {
    std::size_t k = 0;
    for (int dy = 0; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        for (int dz = -1; dz <= 1; ++dz)
          if (dy > 0 || dx > 0 || (dx == 0 && dz > 0)) stencil[k++] = {dx, dy, dz};
  }
  const auto cell_index = [&](int jx, int jy, int jz) {
    return (static_cast<std::size_t>(jy) * nx + static_cast<std::size_t>(jx)) * nz + static_cast<std::size_t>(jz);
  };

  std::size_t i = 0;
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      for (int iz = 0; iz < nz; ++iz) {
        const std::size_t c = cell_index(ix, iy, iz);
        // The neighbour cells of this cell, with the image each is seen through.
        std::array<std::uint32_t, 13> ncell{};
        std::array<std::uint8_t, 13> nimage{};
        std::size_t nn = 0;
        for (const Offset& o : stencil) {
          int jx = ix + o.dx;
          int jy = iy + o.dy;
          const int jz = iz + o.dz;
          int sx = 0;
          int sy = 0;
          if (jz < 0 || jz >= nz) continue;
          if (jx < 0 || jx >= nx) {
            if (!px) continue;
            sx = jx < 0 ? -1 : 1;
            jx -= sx * nx;
          }
          if (jy < 0 || jy >= ny) {
            if (!py) continue;
            sy = jy < 0 ? -1 : 1;
            jy -= sy * ny;
          }
          ncell[nn] = static_cast<std::uint32_t>(cell_index(jx, jy, jz));
          nimage[nn] = NeighborList::code(sx, sy);
          ++nn;
        }
        const std::uint32_t end = cell_start_[c + 1];
        for (; i < end; ++i) {
          out.start[i] = static_cast<std::uint32_t>(out.j.size());
          const Vec3 xi = x[i];
          const double ri = radius[i] + skin;
          for (std::uint32_t j = static_cast<std::uint32_t>(i) + 1; j < end; ++j) {  // own cell: j > i
            const double cut = ri + radius[j];
            if (norm2(xi - x[j]) < cut * cut) {
              out.j.push_back(j);
              out.image.push_back(NeighborList::code(0, 0));
            }
          }
          for (std::size_t k = 0; k < nn; ++k) {
            const Vec3 xs = xi - out.shifts[nimage[k]];  // x_i - (x_j + shift) = (x_i - shift) - x_j
            for (std::uint32_t j = cell_start_[ncell[k]]; j < cell_start_[ncell[k] + 1]; ++j) {
              const double cut = ri + radius[j];
              if (norm2(xs - x[j]) < cut * cut) {
                out.j.push_back(j);
                out.image.push_back(nimage[k]);
              }
            }
          }
        }
      }
    }
  }
  out.start[n] = static_cast<std::uint32_t>(out.j.size());

  // Reverse list: for each j the entries naming it, in increasing entry order.
  const std::size_t m = out.j.size();
  out.rstart.assign(n + 1, 0);
  for (std::size_t k = 0; k < m; ++k) ++out.rstart[out.j[k] + 1];
  for (std::size_t p = 0; p < n; ++p) out.rstart[p + 1] += out.rstart[p];
  out.rentry.resize(m);
  std::vector<std::uint32_t>& fill = scratch_;
  fill.assign(out.rstart.begin(), out.rstart.end() - 1);
  for (std::size_t k = 0; k < m; ++k) out.rentry[fill[out.j[k]]++] = static_cast<std::uint32_t>(k);
}

}  // namespace terra::dem
