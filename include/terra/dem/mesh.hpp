// terra::dem triangle meshes: STL in and out, the mesh topology the contact needs (welded
// vertices, edge neighbours, feature owners), and the closest point of a triangle with the feature
// it lies on (Ericson 2005, Real-Time Collision Detection §5.1.5).
//
// Contact of a sphere with a mesh (engine.cpp uses these pieces). The sphere touches the mesh at
// the local minima of the distance from its centre c to the surface; each one is a contact with
// the normal n = (c − p)/|c − p|, p the closest point. A triangle's closest point lies on its face,
// on one of its edges or on one of its vertices; the same edge point is found by both triangles
// that share the edge, a vertex by all that share it. So that each minimum counts exactly once:
//  - a face point always counts (it belongs to one triangle);
//  - an edge point counts for the edge's owner (the lower triangle index) and only when n lies in
//    the edge's normal cone: n·t ≤ 0 for t the neighbour's in-plane direction away from the edge
//    (else the centre is over the neighbour's face, which counts instead). A flat or concave edge
//    is thus never a contact of its own, a convex edge is;
//  - a vertex point counts for its owner (the lowest incident triangle index) and only when
//    n·(q − v) ≤ 0 for every edge v→q (moving along an edge does not come closer).
// A one-sided mesh (a closed body such as a tire) also needs n on the outer side: n·N > 0 with N
// the face normal, or the sum of the incident face normals for an edge or a vertex; its triangles
// are wound counter-clockwise seen from outside (the STL convention). A two-sided mesh (a sheet,
// a bin wall) pushes from both sides.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "terra/dem/vec3.hpp"

namespace terra::dem {

/// Triangles over shared vertices, in metres.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< counter-clockwise seen from outside
};

/// Read an STL file, binary or ASCII (told apart by the size a binary file of its triangle count
/// has). Coordinates are multiplied by `scale` (0.001 for a file in millimetres). Vertices with
/// bit-identical coordinates are welded. The facet normals of the file are ignored: a triangle's
/// normal comes from its winding. Throws terra::error(io) for an unreadable file and
/// terra::error(bad_input) — naming the file, the facet and the rule — for a malformed one: a
/// short binary file, an ASCII syntax error (with its line), a non-finite coordinate, a
/// degenerate (zero-area) facet, no facets.
auto read_stl(const std::string& path, double scale = 1.0) -> TriangleMesh;
/// The same from the bytes of a file; `name` is the file named in errors.
auto parse_stl(std::string_view bytes, std::string_view name, double scale = 1.0) -> TriangleMesh;
/// Write binary STL (float32, the normals from the winding), atomically (a temporary file, then
/// rename). Throws terra::error(io).
void write_stl(const std::string& path, const TriangleMesh& mesh, std::string_view solid_name = "terra");

/// Where on a triangle the closest point lies.
enum class Feature : std::uint8_t { face, edge0, edge1, edge2, vertex0, vertex1, vertex2 };
// edge k runs from vertex k to vertex (k + 1) % 3

/// The closest point of triangle (a, b, c) to p and its feature (Ericson §5.1.5).
struct ClosestPoint {
  Vec3 point;
  Feature feature = Feature::face;
};
[[nodiscard]] inline auto closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) noexcept
    -> ClosestPoint {
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 ap = p - a;
  const double d1 = dot(ab, ap);
  const double d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Feature::vertex0};
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp);
  const double d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, Feature::vertex1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + (d1 / (d1 - d3)) * ab, Feature::edge0};
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp);
  const double d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, Feature::vertex2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + (d2 / (d2 - d6)) * ac, Feature::edge2};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), Feature::edge1};
  const double denom = 1.0 / (va + vb + vc);
  return {a + (vb * denom) * ab + (vc * denom) * ac, Feature::face};
}

/// The per-triangle and per-vertex data the contact reads, built once from a mesh.
struct MeshTopology {
  static constexpr std::uint32_t none = 0xffffffffU;
  struct Triangle {
    std::array<Vec3, 3> v;        ///< vertices
    Vec3 normal;                  ///< unit, from the winding
    std::array<Vec3, 3> away;     ///< per edge: the neighbour's unit in-plane direction away from it
    std::array<Vec3, 3> edge_normal;  ///< per edge: this normal + the neighbour's (one-sided test)
    std::array<std::uint32_t, 3> vertex{};  ///< vertex indices
    std::uint8_t owns = 0;        ///< bit k: owns edge k; bit 3 + k: owns vertex k
    std::uint8_t has_neighbour = 0;  ///< bit k: edge k has a neighbour (else a free boundary)
  };
  std::vector<Triangle> triangles;
  std::vector<std::uint32_t> ring_start;  ///< per vertex: start of its neighbours in ring (CSR)
  std::vector<std::uint32_t> ring;        ///< the vertices one edge away
  std::vector<Vec3> vertex_normal;        ///< per vertex: the sum of the incident face normals
  std::vector<Vec3> vertices;
  std::size_t non_manifold_edges = 0;     ///< edges of more than two triangles (neighbour: the first)
  double extent = 0.0;                    ///< the largest vertex distance from the origin, m
};

/// Build the topology. Throws terra::error(bad_input) for a degenerate triangle or a vertex index
/// out of range (`name`: the file or object named in the message).
auto build_topology(const TriangleMesh& mesh, std::string_view name) -> MeshTopology;

/// The contact of a sphere centre c with triangle t of m, at most one: true when the feature is a
/// local minimum that t owns (the rules above) within distance `reach` (> 0); then `normal`
/// (unit, mesh to sphere), `point` (on the mesh) and `distance` (> 0) are set.
[[nodiscard]] auto mesh_feature_contact(const MeshTopology& m, std::uint32_t t, const Vec3& c, double reach,
                                        bool one_sided, Vec3& normal, Vec3& point, double& distance) noexcept
    -> bool;

}  // namespace terra::dem
