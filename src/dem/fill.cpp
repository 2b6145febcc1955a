// Random sequential addition of spheres in a cylinder or a box (fill.hpp), on a hash grid of cells of
// edge 2 r_max: a candidate is checked against the 27 cells around it.
#include "terra/dem/fill.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "terra/core/error.hpp"

namespace terra::dem {

namespace {

// Random sequential addition on a hash grid of cells of edge 2 r_max over the box [lo, lo + span]:
// each sphere (radii drawn first, in order) goes to the first of up to max_attempts positions
// draw(r) that overlaps no sphere placed before (a candidate is checked against the 27 cells
// around it).
template <class Draw>
auto place_spheres(std::vector<FillSphere>& out, const Vec3& lo, const Vec3& span, double rmax, int max_attempts,
                   Draw&& draw) -> void {
  const double edge = 2.0 * rmax;
  const int n[3] = {std::max(1, static_cast<int>(std::ceil(span.x / edge))), std::max(1, static_cast<int>(std::ceil(span.y / edge))),
                    std::max(1, static_cast<int>(std::ceil(span.z / edge)))};
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  auto cell_of = [&](double v, double l, int m) { return std::clamp(static_cast<int>(std::floor((v - l) / edge)), 0, m - 1); };
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double r = out[k].radius;
    bool placed = false;
    for (int a = 0; a < max_attempts && !placed; ++a) {
      const Vec3 x = draw(r);
      const int ci = cell_of(x.x, lo.x, n[0]);
      const int cj = cell_of(x.y, lo.y, n[1]);
      const int ck = cell_of(x.z, lo.z, n[2]);
      bool free = true;
      for (int dk = -1; dk <= 1 && free; ++dk)
        for (int dj = -1; dj <= 1 && free; ++dj)
          for (int di = -1; di <= 1 && free; ++di) {
            const int i = ci + di, j = cj + dj, kk = ck + dk;
            if (i < 0 || j < 0 || kk < 0 || i >= n[0] || j >= n[1] || kk >= n[2]) continue;
            for (std::uint32_t q : cells[(static_cast<std::size_t>(kk) * n[1] + j) * n[0] + i]) {
              const double rs = r + out[q].radius;
              if (norm2(x - out[q].x) < rs * rs) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      out[k].x = x;
      cells[(static_cast<std::size_t>(ck) * n[1] + cj) * n[0] + ci].push_back(static_cast<std::uint32_t>(k));
      placed = true;
    }
    if (!placed)
      raise(errc::no_convergence,
            fmt::format("fill: sphere {} of {} found no free place in {} attempts (the insertion is too dense)", k + 1,
                        out.size(), max_attempts));
  }
}

// Radii uniform in mean_radius (1 ± spread), drawn first.
auto draw_radii(std::size_t count, double mean_radius, double spread, std::mt19937_64& rng) -> std::vector<FillSphere> {
  if (!(mean_radius > 0.0)) raise_field("fill radius", fmt::format("{}", mean_radius), "must be > 0 (m)");
  if (!(spread >= 0.0 && spread < 1.0)) raise_field("fill spread", fmt::format("{}", spread), "must satisfy 0 <= spread < 1");
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<FillSphere> out(count);
  for (FillSphere& s : out) s.radius = mean_radius * (1.0 + spread * (2.0 * unit(rng) - 1.0));
  return out;
}

}  // namespace

auto fill_cylinder(const CylinderRegion& region, std::size_t count, double mean_radius, double spread,
                   std::uint64_t seed, int max_attempts) -> std::vector<FillSphere> {
  std::mt19937_64 rng(seed);
  std::vector<FillSphere> out = draw_radii(count, mean_radius, spread, rng);
  const double rmax = mean_radius * (1.0 + spread);
  if (!(region.radius > rmax && region.height > 2.0 * rmax))
    raise_field("fill region", fmt::format("radius {} m, height {} m", region.radius, region.height),
                fmt::format("must hold a sphere of radius {} m", rmax));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vec3 lo{region.cx - region.radius, region.cy - region.radius, region.z_lo};
  const Vec3 span{2.0 * region.radius, 2.0 * region.radius, region.height};
  place_spheres(out, lo, span, rmax, max_attempts, [&](double r) {
    // Uniform in the disc of radius ρ_max = R − r (ρ = ρ_max √u) and in z.
    const double rho = (region.radius - r) * std::sqrt(unit(rng));
    const double phi = 2.0 * std::numbers::pi * unit(rng);
    const double z = region.z_lo + r + (region.height - 2.0 * r) * unit(rng);
    return Vec3{region.cx + rho * std::cos(phi), region.cy + rho * std::sin(phi), z};
  });
  return out;
}

auto fill_box(const BoxRegion& region, std::size_t count, double mean_radius, double spread, std::uint64_t seed,
              int max_attempts) -> std::vector<FillSphere> {
  std::mt19937_64 rng(seed);
  std::vector<FillSphere> out = draw_radii(count, mean_radius, spread, rng);
  const double rmax = mean_radius * (1.0 + spread);
  const Vec3 span = region.hi - region.lo;
  if (!(span.x > 2.0 * rmax && span.y > 2.0 * rmax && span.z > 2.0 * rmax))
    raise_field("fill box", fmt::format("{} x {} x {} m", span.x, span.y, span.z), fmt::format("must hold a sphere of radius {} m", rmax));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  place_spheres(out, region.lo, span, rmax, max_attempts, [&](double r) {
    return Vec3{region.lo.x + r + (span.x - 2.0 * r) * unit(rng), region.lo.y + r + (span.y - 2.0 * r) * unit(rng),
                region.lo.z + r + (span.z - 2.0 * r) * unit(rng)};
  });
  return out;
}

}  // namespace terra::dem
