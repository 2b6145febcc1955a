// Fuzz target: STL meshes (binary and ASCII) through terra::dem::parse_stl, the reader behind
// `terra dem bin --tire FILE.stl`. An accepted mesh has at least one triangle, vertex indices in
// range, finite coordinates, no degenerate facet (its topology builds), a finite enclosed volume
// and finite unit normals.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "terra/dem/mesh.hpp"
#include "terra/dem/tire.hpp"
#include "fuzz_common.hpp"

namespace {
namespace fz = terra::fuzz;
namespace dem = terra::dem;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = fz::as_text(data, size);
  fz::contract("fuzz.stl", [&] {
    const dem::TriangleMesh m = dem::parse_stl(bytes, "fuzz.stl", 0.001);
    fz::require(!m.triangles.empty(), "at least one triangle");
    for (const dem::Vec3& v : m.vertices) {
      fz::require_finite(v.x, "vertex x");
      fz::require_finite(v.y, "vertex y");
      fz::require_finite(v.z, "vertex z");
    }
    for (const auto& t : m.triangles)
      for (std::uint32_t i : t) fz::require(i < m.vertices.size(), "vertex index in range");
    fz::must_succeed("topology of an accepted mesh", [&] {
      const dem::MeshTopology topo = dem::build_topology(m, "fuzz.stl");
      for (const auto& t : topo.triangles)
        fz::require(std::abs(dem::norm(t.normal) - 1.0) < 1e-9, "unit facet normal");
      fz::require_finite(dem::mesh_volume(m), "enclosed volume");
    });
  });
  return 0;
}
