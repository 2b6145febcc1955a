// STL reading and writing, and the mesh topology of mesh.hpp.
#include "terra/dem/mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::dem {

namespace {

constexpr std::size_t binary_header = 84;  // 80 bytes of text, then the uint32 facet count
constexpr std::size_t binary_facet = 50;   // normal, 3 vertices (float32 each), uint16 attribute

// Welds vertices with bit-identical coordinates while triangles are added.
class Welder {
 public:
  Welder(TriangleMesh& m, std::string_view name) : m_(m), name_(name) {}
  void add(std::size_t facet, const std::array<Vec3, 3>& v) {
    std::array<std::uint32_t, 3> t{};
    for (int k = 0; k < 3; ++k) {
      if (!(std::isfinite(v[k].x) && std::isfinite(v[k].y) && std::isfinite(v[k].z)))
        raise_field(fmt::format("facet {} vertex {}", facet + 1, k + 1),
                    fmt::format("({}, {}, {})", v[k].x, v[k].y, v[k].z), "must be finite", name_);
      const Key key{std::bit_cast<std::uint64_t>(v[k].x), std::bit_cast<std::uint64_t>(v[k].y),
                    std::bit_cast<std::uint64_t>(v[k].z)};
      auto [it, added] = index_.try_emplace(key, static_cast<std::uint32_t>(m_.vertices.size()));
      if (added) m_.vertices.push_back(v[k]);
      t[static_cast<std::size_t>(k)] = it->second;
    }
    m_.triangles.push_back(t);
  }

 private:
  using Key = std::array<std::uint64_t, 3>;
  TriangleMesh& m_;
  std::string_view name_;
  std::map<Key, std::uint32_t> index_;
};

auto read_float(const char* p) -> double {
  static_assert(sizeof(float) == 4);
  std::uint32_t u = 0;
  std::memcpy(&u, p, 4);
  if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
  return static_cast<double>(std::bit_cast<float>(u));
}

auto read_u32(const char* p) -> std::uint32_t {
  std::uint32_t u = 0;
  std::memcpy(&u, p, 4);
  if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
  return u;
}

auto parse_binary(std::string_view b, std::string_view name, double scale) -> TriangleMesh {
  const std::uint32_t n = read_u32(b.data() + 80);
  TriangleMesh m;
  Welder weld(m, name);
  for (std::size_t f = 0; f < n; ++f) {
    const char* p = b.data() + binary_header + f * binary_facet + 12;  // skip the normal
    std::array<Vec3, 3> v;
    for (std::size_t k = 0; k < 3; ++k)
      v[k] = {scale * read_float(p + 12 * k), scale * read_float(p + 12 * k + 4), scale * read_float(p + 12 * k + 8)};
    weld.add(f, v);
  }
  return m;
}

// ASCII STL: solid NAME { facet normal x y z outer loop vertex x y z (3x) endloop endfacet } endsolid
class AsciiReader {
 public:
  AsciiReader(std::string_view text, std::string_view name) : s_(text), name_(name) {}

  auto parse(double scale) -> TriangleMesh {
    TriangleMesh m;
    Welder weld(m, name_);
    expect("solid");
    skip_line();  // the solid's name, if any
    for (std::size_t f = 0;; ++f) {
      const std::string_view w = word();
      if (w == "endsolid" || w.empty()) break;
      if (w != "facet") fail(w, "'facet' or 'endsolid'");
      expect("normal");
      for (int k = 0; k < 3; ++k) number();  // ignored: the normal comes from the winding
      expect("outer");
      expect("loop");
      std::array<Vec3, 3> v;
      for (auto& x : v) {
        expect("vertex");
        x.x = scale * number();
        x.y = scale * number();
        x.z = scale * number();
      }
      expect("endloop");
      expect("endfacet");
      weld.add(f, v);
    }
    return m;
  }

 private:
  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_])) != 0) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  void skip_line() {
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
  }
  auto word() -> std::string_view {
    skip_space();
    const std::size_t b = pos_;
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_])) == 0) ++pos_;
    return s_.substr(b, pos_ - b);
  }
  void expect(std::string_view want) {
    const std::string_view w = word();
    if (w != want) fail(w, fmt::format("'{}'", want));
  }
  auto number() -> double {
    const std::string_view w = word();
    const std::string t(w);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size()) fail(w, "a number");
    return v;
  }
  [[noreturn]] void fail(std::string_view got, std::string_view want) const {
    const std::string shown = got.empty() ? std::string("end of file") : fmt::format("'{}'", got.substr(0, 40));
    raise_field(fmt::format("line {}", line_), shown, fmt::format("ASCII STL expects {} here", want), name_);
  }

  std::string_view s_;
  std::string_view name_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

}  // namespace

auto parse_stl(std::string_view bytes, std::string_view name, double scale) -> TriangleMesh {
  if (!(scale > 0.0 && std::isfinite(scale))) raise_field("scale", fmt::format("{}", scale), "must be > 0", name);
  TriangleMesh m;
  const bool sized_binary = bytes.size() >= binary_header &&
                            bytes.size() == binary_header + binary_facet * read_u32(bytes.data() + 80);
  const bool says_solid = bytes.substr(0, 5) == "solid";
  if (sized_binary) {
    m = parse_binary(bytes, name, scale);
  } else if (says_solid) {
    m = AsciiReader(bytes, name).parse(scale);
  } else if (bytes.size() >= binary_header) {
    const std::uint64_t n = read_u32(bytes.data() + 80);
    raise_field("size", fmt::format("{} bytes", bytes.size()),
                fmt::format("a binary STL of {} facets has {} bytes (and an ASCII one starts with 'solid')", n,
                            binary_header + binary_facet * n),
                name);
  } else {
    raise_field("size", fmt::format("{} bytes", bytes.size()),
                "a binary STL has at least 84 bytes (and an ASCII one starts with 'solid')", name);
  }
  if (m.triangles.empty()) raise_field("facets", "0", "an STL mesh needs at least one facet", name);
  (void)build_topology(m, name);  // reject degenerate facets here, where the file is known
  return m;
}

auto read_stl(const std::string& path, double scale) -> TriangleMesh {
  std::ifstream f(path, std::ios::binary);
  if (!f) raise(errc::io, fmt::format("{}: cannot open STL file", path));
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) raise(errc::io, fmt::format("{}: read error", path));
  const std::string bytes = ss.str();
  return parse_stl(bytes, path, scale);
}

void write_stl(const std::string& path, const TriangleMesh& mesh, std::string_view solid_name) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) raise(errc::io, fmt::format("{}: cannot write STL file", tmp));
    char header[80] = {};
    const std::string text = fmt::format("binary STL written by terra: {}", solid_name);
    // never 'solid' first: readers would take the file for ASCII
    std::memcpy(header, text.data(), std::min(text.size(), sizeof header));
    f.write(header, sizeof header);
    auto put_u32 = [&](std::uint32_t u) {
      if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
      f.write(reinterpret_cast<const char*>(&u), 4);
    };
    auto put_float = [&](double d) { put_u32(std::bit_cast<std::uint32_t>(static_cast<float>(d))); };
    put_u32(static_cast<std::uint32_t>(mesh.triangles.size()));
    for (const auto& t : mesh.triangles) {
      const Vec3& a = mesh.vertices.at(t[0]);
      const Vec3& b = mesh.vertices.at(t[1]);
      const Vec3& c = mesh.vertices.at(t[2]);
      Vec3 n = cross(b - a, c - a);
      const double l = norm(n);
      if (l > 0.0) n *= 1.0 / l;
      for (const Vec3& v : {n, a, b, c}) {
        put_float(v.x);
        put_float(v.y);
        put_float(v.z);
      }
      const char attribute[2] = {0, 0};
      f.write(attribute, 2);
    }
    f.flush();
    if (!f) raise(errc::io, fmt::format("{}: write failed", tmp));
  }
  runtime::commit_durably(tmp, path);
}

auto build_topology(const TriangleMesh& mesh, std::string_view name) -> MeshTopology {
  MeshTopology m;
  m.vertices = mesh.vertices;
  const std::size_t nv = mesh.vertices.size();
  const std::size_t nt = mesh.triangles.size();
  m.triangles.resize(nt);
  m.vertex_normal.assign(nv, Vec3{});
  for (const Vec3& v : mesh.vertices) m.extent = std::max(m.extent, norm(v));

  // Faces: vertices, unit normals; a facet with no area (relative to its longest edge) has none.
  for (std::size_t t = 0; t < nt; ++t) {
    MeshTopology::Triangle& T = m.triangles[t];
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t vi = mesh.triangles[t][k];
      if (vi >= nv)
        raise_field(fmt::format("triangle {} vertex {}", t + 1, k + 1), fmt::format("{}", vi),
                    fmt::format("must be < {} (the vertex count)", nv), name);
      T.vertex[k] = vi;
      T.v[k] = mesh.vertices[vi];
    }
    const Vec3 n = cross(T.v[1] - T.v[0], T.v[2] - T.v[0]);
    const double l2 = std::max({norm2(T.v[1] - T.v[0]), norm2(T.v[2] - T.v[1]), norm2(T.v[0] - T.v[2])});
    const double area2 = norm(n);  // twice the area
    if (!(area2 > 1e-12 * l2) || !std::isfinite(area2))
      raise_field(fmt::format("facet {}", t + 1), fmt::format("area {:.3g} m^2", 0.5 * area2),
                  "must not be degenerate (its three vertices on a line)", name);
    T.normal = (1.0 / area2) * n;
    for (std::size_t k = 0; k < 3; ++k) m.vertex_normal[T.vertex[k]] += T.normal;
  }

  // Edges: sort the (lo, hi, triangle, k) records so that the triangles of an edge are adjacent.
  struct EdgeRef {
    std::uint32_t lo, hi, tri;
    std::uint8_t k;
  };
  std::vector<EdgeRef> edges;
  edges.reserve(3 * nt);
  for (std::size_t t = 0; t < nt; ++t)
    for (std::uint8_t k = 0; k < 3; ++k) {
      const std::uint32_t a = m.triangles[t].vertex[k];
      const std::uint32_t b = m.triangles[t].vertex[(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<std::uint32_t>(t), k});
    }
  std::sort(edges.begin(), edges.end(), [](const EdgeRef& x, const EdgeRef& y) {
    return std::tie(x.lo, x.hi, x.tri) < std::tie(y.lo, y.hi, y.tri);
  });
  std::vector<std::vector<std::uint32_t>> ring(nv);
  for (std::size_t b = 0; b < edges.size();) {
    std::size_t e = b + 1;
    while (e < edges.size() && edges[e].lo == edges[b].lo && edges[e].hi == edges[b].hi) ++e;
    if (e - b > 2) ++m.non_manifold_edges;
    ring[edges[b].lo].push_back(edges[b].hi);
    ring[edges[b].hi].push_back(edges[b].lo);
    for (std::size_t q = b; q < e; ++q) {
      MeshTopology::Triangle& T = m.triangles[edges[q].tri];
      const std::uint8_t k = edges[q].k;
      T.edge_normal[k] = T.normal;
      if (q == b) T.owns |= static_cast<std::uint8_t>(1U << k);  // the lowest index owns the edge
      if (e - b < 2) continue;                                    // a free boundary edge
      const EdgeRef& other = edges[q == b ? b + 1 : b];  // the neighbour (the first for a non-manifold edge)
      const MeshTopology::Triangle& U = m.triangles[other.tri];
      const Vec3 a = T.v[k];
      const Vec3 dir = T.v[(k + 1) % 3] - a;
      const Vec3 u = (1.0 / norm(dir)) * dir;
      const Vec3 w = U.v[(other.k + 2) % 3] - a;  // the neighbour's third vertex
      const Vec3 away = w - dot(w, u) * u;
      T.away[k] = (1.0 / norm(away)) * away;
      T.edge_normal[k] = T.normal + U.normal;
      T.has_neighbour |= static_cast<std::uint8_t>(1U << k);
    }
    b = e;
  }
  // Vertices: the lowest incident triangle owns each; the ring (CSR) for the vertex test.
  std::vector<std::uint32_t> owner(nv, MeshTopology::none);
  for (std::size_t t = 0; t < nt; ++t)
    for (std::size_t k = 0; k < 3; ++k) {
      std::uint32_t& o = owner[m.triangles[t].vertex[k]];
      if (o == MeshTopology::none) {
        o = static_cast<std::uint32_t>(t);
        m.triangles[t].owns |= static_cast<std::uint8_t>(1U << (3 + k));
      }
    }
  m.ring_start.assign(nv + 1, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    std::sort(ring[v].begin(), ring[v].end());
    ring[v].erase(std::unique(ring[v].begin(), ring[v].end()), ring[v].end());
    m.ring_start[v + 1] = m.ring_start[v] + static_cast<std::uint32_t>(ring[v].size());
  }
  m.ring.reserve(m.ring_start[nv]);
  for (const auto& r : ring) m.ring.insert(m.ring.end(), r.begin(), r.end());
  return m;
}

auto mesh_feature_contact(const MeshTopology& m, std::uint32_t t, const Vec3& c, double reach, bool one_sided,
                          Vec3& normal, Vec3& point, double& distance) noexcept -> bool {
  // Tolerance of the cone tests (a cosine): a centre exactly over an edge or a vertex of a flat
  // mesh passes them despite rounding; a second count of the same point is removed by the engine.
  constexpr double cone_tol = 1e-10;
  const MeshTopology::Triangle& T = m.triangles[t];
  const double h = dot(c - T.v[0], T.normal);  // height over the face's plane
  if (!(std::abs(h) < reach)) return false;
  const ClosestPoint cp = closest_point_on_triangle(c, T.v[0], T.v[1], T.v[2]);
  const Vec3 d = c - cp.point;
  const double dist2 = norm2(d);
  if (!(dist2 < reach * reach && dist2 > 0.0)) return false;
  const double dist = std::sqrt(dist2);
  const Vec3 n = (1.0 / dist) * d;
  switch (cp.feature) {
    case Feature::face:
      if (one_sided && !(h > 0.0)) return false;
      break;
    case Feature::edge0:
    case Feature::edge1:
    case Feature::edge2: {
      const auto k = static_cast<std::size_t>(cp.feature) - static_cast<std::size_t>(Feature::edge0);
      if ((T.owns & (1U << k)) == 0) return false;
      if ((T.has_neighbour & (1U << k)) != 0 && dot(n, T.away[k]) > cone_tol) return false;
      if (one_sided && !(dot(n, T.edge_normal[k]) > 0.0)) return false;
      break;
    }
    default: {
      const auto k = static_cast<std::size_t>(cp.feature) - static_cast<std::size_t>(Feature::vertex0);
      if ((T.owns & (1U << (3 + k))) == 0) return false;
      const std::uint32_t v = T.vertex[k];
      const Vec3 pv = m.vertices[v];
      for (std::uint32_t r = m.ring_start[v]; r < m.ring_start[v + 1]; ++r) {
        const Vec3 e = m.vertices[m.ring[r]] - pv;
        if (dot(n, e) > cone_tol * norm(e)) return false;
      }
      if (one_sided && !(dot(n, m.vertex_normal[v]) > 0.0)) return false;
      break;
    }
  }
  normal = n;
  point = cp.point;
  distance = dist;
  return true;
}

}  // namespace terra::dem
