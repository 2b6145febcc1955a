// Triangle-mesh walls (dem/mesh.hpp, dem/engine.hpp): STL in and out (binary, ASCII, the errors),
// the topology of a closed box, the one-contact-per-minimum rules (a sphere on a fine flat mesh
// hits exactly as on a plane wherever it lands: face, edge, diagonal, vertex; a box's convex edge
// and corner; a concave groove's two faces), one- and two-sided meshes, prescribed translation
// and rotation (the surface velocity in the contact, the pose), the tangential history carried
// across triangles, the force/torque monitor, and a restart with a turning mesh.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "terra/dem/engine.hpp"
#include "terra/dem/integrator.hpp"
#include "terra/dem/mesh.hpp"
#include "terra/core/error.hpp"
#include "wall_support.hpp"

namespace dem = terra::dem;
using dem::Vec3;

namespace {

using namespace wall_support;

// A flat square plate of nx × nx squares of side a at height z, centred on (0, 0), each square
// split along its diagonal, wound so the normal is +z.
auto plate(int nx, double a, double z) -> dem::TriangleMesh {
  dem::TriangleMesh m;
  const double h = 0.5 * nx * a;
  for (int j = 0; j <= nx; ++j)
    for (int i = 0; i <= nx; ++i) m.vertices.push_back({-h + i * a, -h + j * a, z});
  auto id = [nx](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < nx; ++j)
    for (int i = 0; i < nx; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// A closed box [lo, lo + size], outward winding.
auto box(const Vec3& lo, double size) -> dem::TriangleMesh {
  dem::TriangleMesh m;
  for (int k = 0; k < 8; ++k) m.vertices.push_back(lo + size * Vec3{double(k & 1), double((k >> 1) & 1), double((k >> 2) & 1)});
  // vertex k = (x, y, z) bits; each face a quad counter-clockwise seen from outside
  const std::uint32_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

// Drop one sphere at speed u onto a wall and record the largest overlap-related force and the
// rebound; `most` is the most mesh contacts seen at once.
struct Drop {
  double max_force = 0.0;
  double rebound = 0.0;
  std::size_t most = 0;
};
auto drop(dem::Engine& e, const Vec3& x, double u, bool use_mesh) -> Drop {
  e.add_sphere(0, x, r0, 0, {0.0, 0.0, -u});
  const double dt = dem::rayleigh_step(e.particles(), table(0.5, 0.0), 0.1);
  Drop d;
  for (int s = 0; s < 20000; ++s) {
    e.step(dt);
    const dem::WallLoad& l = use_mesh ? e.mesh_load(0) : e.plane_load(0);
    d.max_force = std::max(d.max_force, -l.force.z);
    d.most = std::max(d.most, e.stats().mesh_contacts);
    if (e.particles().velocity[0].z > 0.0 && l.contacts == 0 && s > 10) break;
  }
  d.rebound = e.particles().velocity[0].z / u;
  return d;
}

auto temp_path(const std::string& name) -> std::string {
  return (std::filesystem::temp_directory_path() / ("terra_test_mesh_" + name)).string();
}

auto message_of(auto&& f) -> std::string {
  try {
    f();
  } catch (const terra::error& e) {
    CHECK(e.code() == terra::errc::bad_input);
    return e.what();
  }
  FAIL("no terra::error");
  return {};
}

}  // namespace

TEST_CASE("mesh: STL binary and ASCII round trip, welded vertices, closed-box topology", "[dem][mesh]") {
  const dem::TriangleMesh b = box({0.0, 0.0, 0.0}, 0.5);
  const std::string path = temp_path("box.stl");
  dem::write_stl(path, b);
  CHECK(std::filesystem::file_size(path) == 84 + 50 * 12);
  const dem::TriangleMesh r = dem::read_stl(path);
  std::filesystem::remove(path);
  REQUIRE(r.vertices.size() == 8);  // 36 facet corners welded to 8 vertices
  REQUIRE(r.triangles.size() == 12);
  for (std::size_t t = 0; t < 12; ++t)
    for (std::size_t k = 0; k < 3; ++k) CHECK(r.vertices[r.triangles[t][k]] == b.vertices[b.triangles[t][k]]);

  const dem::MeshTopology topo = dem::build_topology(r, "box");
  int owned_edges = 0;
  int owned_vertices = 0;
  for (const auto& t : topo.triangles) {
    CHECK(t.has_neighbour == 7);  // closed: every edge has a neighbour
    for (int k = 0; k < 3; ++k) {
      owned_edges += (t.owns >> k) & 1;
      owned_vertices += (t.owns >> (3 + k)) & 1;
    }
  }
  CHECK(owned_edges == 18);  // each edge counted by one triangle
  CHECK(owned_vertices == 8);
  CHECK(topo.non_manifold_edges == 0);
  CHECK(topo.triangles[0].normal.z == Approx(-1.0));  // the bottom face points down (outward)

  const std::string ascii =
      "solid plate\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1000 0 0\n   vertex 1000 1000 0\n"
      "  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1000 1000 0\n"
      "   vertex 0 1000 0\n  endloop\n endfacet\nendsolid plate\n";
  const dem::TriangleMesh a = dem::parse_stl(ascii, "plate.stl", 0.001);  // millimetres
  CHECK(a.vertices.size() == 4);
  CHECK(a.triangles.size() == 2);
  CHECK(a.vertices[1].x == Approx(1.0));
}

TEST_CASE("mesh: a malformed STL is refused with the file, the facet or line, and the rule", "[dem][mesh]") {
  std::string m = message_of([] { (void)dem::parse_stl(std::string(100, 'x'), "short.stl"); });
  CHECK(m.find("short.stl") != std::string::npos);
  CHECK(m.find("binary STL") != std::string::npos);
  m = message_of([] {
    (void)dem::parse_stl("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n", "bad.stl");
  });
  CHECK(m.find("bad.stl") != std::string::npos);
  CHECK(m.find("line 4") != std::string::npos);
  CHECK(m.find("a number") != std::string::npos);
  m = message_of([] {
    (void)dem::parse_stl("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex nan 1 0\n"
                         "endloop\nendfacet\nendsolid\n",
                         "nan.stl");
  });
  CHECK(m.find("facet 1 vertex 3") != std::string::npos);
  CHECK(m.find("finite") != std::string::npos);
  m = message_of([] {
    (void)dem::parse_stl("solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\n"
                         "endloop\nendfacet\nendsolid\n",
                         "line.stl");
  });
  CHECK(m.find("facet 1") != std::string::npos);
  CHECK(m.find("degenerate") != std::string::npos);
  m = message_of([] { (void)dem::parse_stl("solid empty\nendsolid empty\n", "empty.stl"); });
  CHECK(m.find("at least one facet") != std::string::npos);
  CHECK_THROWS_AS(dem::read_stl("/nonexistent/terra.stl"), terra::error);
}

TEST_CASE("mesh: a sphere on a fine flat mesh hits exactly as on a plane, on a face, an edge or a vertex",
          "[dem][mesh]") {
  const dem::MaterialTable mt = table(0.5, 0.0);
  // The plane's answer.
  dem::Engine ep = engine(mt, {});
  ep.add_plane({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 1);
  const Drop ref = drop(ep, {0.0, 0.0, r0 + 1e-5}, 0.5, false);
  REQUIRE(ref.max_force > 0.0);
  REQUIRE(ref.rebound == Approx(0.5).margin(0.05));
  // Squares of side 0.8 r: the sphere touches several triangles' planes at once.
  const double a = 0.8 * r0;
  const Vec3 spots[] = {
      {0.3 * a, 0.1 * a, 0.0},  // inside a face
      {0.5 * a, 0.0, 0.0},      // over an axis-parallel edge
      {0.3 * a, 0.3 * a, 0.0},  // over a diagonal edge
      {0.0, 0.0, 0.0},          // over a vertex (six triangles meet)
      {a, 2.0 * a, 0.0},        // over another vertex
  };
  for (const Vec3& at : spots) {
    CAPTURE(at.x / a, at.y / a);
    dem::Engine em = engine(mt, {});
    em.add_mesh(plate(10, a, 0.0), {}, 1);
    const Drop d = drop(em, at + Vec3{0.0, 0.0, r0 + 1e-5}, 0.5, true);
    CHECK(d.most == 1);  // one contact at a time, never the same point twice
    CHECK(d.max_force == Approx(ref.max_force).epsilon(1e-9));
    CHECK(d.rebound == Approx(ref.rebound).epsilon(1e-9));
  }
}

TEST_CASE("mesh: a box's convex edge and corner give one contact each, along the normal from the feature",
          "[dem][mesh]") {
  const dem::MaterialTable mt = table(0.5, 0.0);
  const double s = 0.02;
  const double gap = 0.7 * r0;  // centre distance from the feature
  struct Case {
    Vec3 centre;
    Vec3 normal;
  };
  const double c = gap / std::sqrt(2.0);
  const double c3 = gap / std::sqrt(3.0);
  const Case cases[] = {
      {{s + c, 0.5 * s, s + c}, {std::sqrt(0.5), 0.0, std::sqrt(0.5)}},                    // the edge x = s, z = s
      {{s + c3, s + c3, s + c3}, {1.0 / std::sqrt(3.0), 1.0 / std::sqrt(3.0), 1.0 / std::sqrt(3.0)}},  // a corner
      {{s - 0.5 * r0, 0.5 * s, s + gap}, {0.0, 0.0, 1.0}},  // on the top face, near the edge: the face only
  };
  for (bool one_sided : {true, false}) {
    for (const Case& k : cases) {
      CAPTURE(one_sided, k.centre.x, k.centre.z);
      dem::Engine e = engine(mt, {});
      e.add_mesh(box({0.0, 0.0, 0.0}, s), {}, 1, one_sided);
      e.add_sphere(0, k.centre, r0, 0);
      e.compute_forces();
      REQUIRE(e.stats().mesh_contacts == 1);
      const Vec3 f = e.particles().force[0];
      CHECK(dot(f, k.normal) == Approx(norm(f)).epsilon(1e-12));
      CHECK(e.mesh_load(0).force.x == Approx(-f.x));
    }
  }
}

TEST_CASE("mesh: one-sided meshes push outward only, two-sided both ways", "[dem][mesh]") {
  const dem::MaterialTable mt = table(0.5, 0.0);
  for (bool one_sided : {true, false}) {
    dem::Engine e = engine(mt, {});
    e.add_mesh(plate(4, 0.01, 0.0), {}, 1, one_sided);
    e.add_sphere(0, {0.001, 0.002, -0.5 * r0}, r0, 0);  // below the plate (behind its normal)
    e.compute_forces();
    CHECK(e.stats().mesh_contacts == (one_sided ? 0U : 1U));
    if (!one_sided) {
      CHECK(e.particles().force[0].z < 0.0);
    }
  }
}

TEST_CASE("mesh: a sphere in a concave groove rests on both faces, and the monitor carries its weight",
          "[dem][mesh]") {
  // Two faces at ±45° meeting along the y axis (a V), each a strip of triangles.
  dem::TriangleMesh v;
  const double L = 0.01;
  const double w = 0.006;
  v.vertices = {{-w, -L, w}, {0.0, -L, 0.0}, {w, -L, w}, {-w, L, w}, {0.0, L, 0.0}, {w, L, w}};
  v.triangles = {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}};  // normals up and inward
  dem::MaterialTable mt = table(0.2, 0.5);
  dem::Engine e = engine(mt, {0.0, 0.0, -g0});
  const Vec3 ref{0.003, 0.002, 0.0};
  e.add_mesh(v, ref, 1);
  e.add_sphere(0, {0.0, 0.0, std::sqrt(2.0) * r0 + 1e-5}, r0, 0);
  const double dt = dem::rayleigh_step(e.particles(), mt, 0.2);
  for (int s = 0; s < 8000; ++s) e.step(dt);
  CHECK(e.stats().mesh_contacts == 2);
  const dem::WallLoad& l = e.mesh_load(0);
  CHECK(l.contacts == 1);  // one sphere touching
  CHECK(l.force.z == Approx(-mass() * g0).epsilon(1e-6));
  CHECK(std::abs(l.force.x) < 1e-9 * mass() * g0);
  // The moment about the reference point: of the weight at the sphere's centre, (x − p) × F.
  const Vec3 expect = cross(e.particles().position[0] - ref, l.force);
  CHECK(l.torque.x == Approx(expect.x).epsilon(1e-6));
  CHECK(l.torque.y == Approx(expect.y).epsilon(1e-6));
}

TEST_CASE("mesh: a translating plate drives a sphere exactly as a moving plane, across many triangles",
          "[dem][mesh]") {
  // The sphere starts at rest on a plate moving at u: friction sets it rolling at 2u/7 while the
  // contact point runs across the plate's small triangles. Equal trajectories need the
  // tangential history carried from triangle to triangle.
  const dem::MaterialTable mt = table(0.5, 0.3);
  const double u = 0.05;
  const double a = 0.5 * r0;
  dem::Engine ep = engine(mt, {0.0, 0.0, -g0});
  dem::Engine em = engine(mt, {0.0, 0.0, -g0});
  ep.add_plane({}, {0.0, 0.0, 1.0}, 1);
  ep.set_plane_velocity(0, {u, 0.0, 0.0});
  em.add_mesh(plate(120, a, 0.0), {}, 1);
  em.set_mesh_motion(0, {u, 0.0, 0.0}, {});
  // rest on the plate first (the static overlap), then let the plate move
  const Vec3 x0{0.1 * a, 0.2 * a, r0 - 5e-6};
  ep.add_sphere(0, x0, r0, 0);
  em.add_sphere(0, x0, r0, 0);
  const double dt = dem::rayleigh_step(ep.particles(), mt, 0.2);
  const int steps = 5000;
  double worst = 0.0;
  for (int s = 0; s < steps; ++s) {
    ep.step(dt);
    em.step(dt);
    worst = std::max(worst, norm(ep.particles().position[0] - em.particles().position[0]));
  }
  const Vec3 vx = em.particles().velocity[0];
  CHECK(vx.x == Approx(2.0 / 7.0 * u).epsilon(0.02));  // rolling on the plate
  // the contact travelled across many triangles in the plate's frame
  CHECK((u - vx.x) * steps * dt > 10 * a);
  CHECK(worst < 1e-9 * r0);
  CHECK(em.stats().mesh_rebuilds > 5);
}

TEST_CASE("mesh: a turning plate drags a sphere along ω × (x − p), and the pose follows ω t", "[dem][mesh]") {
  const dem::MaterialTable mt = table(0.5, 0.5);
  const double omega = 2.0;
  const Vec3 pivot{-0.02, 0.0, 0.0};
  dem::Engine em = engine(mt, {0.0, 0.0, -g0});
  em.add_mesh(plate(40, 0.5 * r0, 0.0), pivot, 1);
  em.set_mesh_motion(0, {}, {0.0, 0.0, omega});
  em.add_sphere(0, {0.0, 0.0, r0 - 5e-6}, r0, 0);
  // The first force pass after the plate starts turning equals that on a plane translating at
  // the surface velocity under the sphere, ω × (x − p) = (0, ω 0.02, 0).
  dem::Engine ep = engine(mt, {0.0, 0.0, -g0});
  ep.add_plane({}, {0.0, 0.0, 1.0}, 1);
  ep.set_plane_velocity(0, {0.0, omega * 0.02, 0.0});
  ep.add_sphere(0, {0.0, 0.0, r0 - 5e-6}, r0, 0);
  const double dt = dem::rayleigh_step(em.particles(), mt, 0.2);
  em.step(dt);
  ep.step(dt);
  const Vec3 fm = em.particles().force[0];
  const Vec3 fp = ep.particles().force[0];
  CHECK(fm.y == Approx(fp.y).epsilon(1e-6));
  CHECK(fm.y > 0.0);
  CHECK(std::abs(fm.x) < 1e-4 * std::abs(fm.y));  // the plate turned by ω dt before the pass
  // The pose after a quarter turn: the rotation matrix of π/2 about z.
  const int quarter = static_cast<int>(std::round(0.5 * std::numbers::pi / omega / dt));
  for (int s = 1; s < quarter; ++s) em.step(dt);
  const double angle = omega * quarter * dt;
  const dem::Mat3 R = em.mesh(0).rotation;
  CHECK(R.r0.x == Approx(std::cos(angle)).margin(1e-12));
  CHECK(R.r0.y == Approx(-std::sin(angle)).margin(1e-12));
  CHECK(R.r1.x == Approx(std::sin(angle)).margin(1e-12));
  CHECK(R.r2.z == Approx(1.0).margin(1e-12));
  CHECK(em.mesh(0).point == pivot);
}

TEST_CASE("mesh: a restart with a turning, translating mesh continues bit for bit", "[dem][mesh]") {
  const dem::MaterialTable mt = table(0.5, 0.5, 0.1);
  auto make = [&] {
    dem::Engine e = engine(mt, {0.0, 0.0, -g0});
    e.add_plane({0.0, 0.0, -0.01}, {0.0, 0.0, 1.0}, 1);
    e.add_mesh(plate(20, r0, 0.0), {0.001, 0.0, 0.0}, 1);
    return e;
  };
  dem::Engine a = make();
  std::uint32_t id = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) a.add_sphere(id++, {(i - 1.5) * 2.2 * r0, (j - 1.5) * 2.2 * r0, 1.02 * r0}, r0, 0);
  a.set_mesh_motion(0, {0.01, 0.0, -0.001}, {0.0, 0.3, 1.0});
  const double dt = dem::rayleigh_step(a.particles(), mt, 0.2);
  for (int s = 0; s < 300; ++s) a.step(dt);
  const std::string path = temp_path("restart.ckpt");
  a.save_checkpoint(path);
  for (int s = 0; s < 300; ++s) a.step(dt);

  dem::Engine b = make();
  b.load_checkpoint(path);
  std::filesystem::remove(path);
  for (int s = 0; s < 300; ++s) b.step(dt);
  REQUIRE(a.size() == b.size());
  CHECK(a.stats().mesh_contacts > 0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a.particles().position[i] == b.particles().position[i]);
    CHECK(a.particles().angular_velocity[i] == b.particles().angular_velocity[i]);
  }
  CHECK(a.mesh(0).point == b.mesh(0).point);
  CHECK(a.mesh(0).rotation.r0 == b.mesh(0).rotation.r0);
  CHECK(a.mesh_load(0).force == b.mesh_load(0).force);

  // A checkpoint of an engine without the mesh is refused, naming the field.
  dem::Engine c = engine(mt, {0.0, 0.0, -g0});
  c.add_plane({0.0, 0.0, -0.01}, {0.0, 0.0, 1.0}, 1);
  c.add_sphere(0, {0.0, 0.0, 0.01}, r0, 0);
  c.save_checkpoint(path);
  dem::Engine d = make();
  const std::string m = message_of([&] { d.load_checkpoint(path); });
  std::filesystem::remove(path);
  CHECK(m.find("checkpoint meshes") != std::string::npos);
}
