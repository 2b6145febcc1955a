// Tire meshes (tire.hpp).
#include "terra/dem/tire.hpp"

#include "common/json.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "terra/core/error.hpp"

namespace terra::dem {

auto TireGeometry::slick() -> TireGeometry { return {}; }

auto TireGeometry::treaded() -> TireGeometry {
  TireGeometry g;
  g.grooves = 66;  // pitch 30 mm
  g.groove_width = 0.006;
  g.groove_depth = 0.008;
  g.circ_grooves = 4;
  g.circ_groove_width = 0.010;
  g.circ_groove_depth = 0.008;
  return g;
}

void validate(const TireGeometry& g) {
  auto num = [](double v) { return fmt::format("{}", v); };
  check_rows(g);
  if (!(g.shoulder_radius >= 0.0 && g.shoulder_radius < 0.5 * g.width))
    raise_field("shoulder_radius", num(g.shoulder_radius), fmt::format("must satisfy 0 <= r_s < width / 2 = {} m", 0.5 * g.width));
  if (!(g.shoulder_radius < 0.5 * g.outer_radius)) raise_field("shoulder_radius", num(g.shoulder_radius), "must be < outer radius / 2");
  if (!(g.max_facet > 0.0 && g.max_facet <= 0.1 * g.outer_radius))
    raise_field("max_facet", num(g.max_facet), fmt::format("must satisfy 0 < facet <= R / 10 = {} m", 0.1 * g.outer_radius));
  if (g.grooves < 0 || g.grooves > 1000) raise_field("grooves", fmt::format("{}", g.grooves), "must satisfy 0 <= grooves <= 1000");
  if (g.grooves > 0) {
    const double pitch = 2.0 * std::numbers::pi * g.outer_radius / g.grooves;
    if (!(g.groove_depth > 0.0 && g.groove_depth < g.outer_radius - g.shoulder_radius - 0.1 * g.outer_radius))
      raise_field("groove_depth", num(g.groove_depth), "must be > 0 and leave the carcass (R - r_s - depth > R/10)");
    const double lean = g.groove_depth * std::tan(g.draft_deg * std::numbers::pi / 180.0);
    if (!(g.groove_width > 2.0 * lean + 1e-4 && g.groove_width < pitch - 1e-4))
      raise_field("groove_width", num(g.groove_width),
                  fmt::format("must satisfy 2 depth tan(draft) = {:.4g} m < width < pitch = {:.4g} m", 2.0 * lean, pitch));
  }
  if (g.circ_grooves < 0 || g.circ_grooves > 20)
    raise_field("circ_grooves", fmt::format("{}", g.circ_grooves), "must satisfy 0 <= count <= 20");
  if (g.circ_grooves > 0) {
    const double crown = g.width - 2.0 * g.shoulder_radius;
    if (!(g.circ_groove_depth > 0.0 && g.circ_groove_depth < g.outer_radius - g.shoulder_radius - 0.1 * g.outer_radius))
      raise_field("circ_groove_depth", num(g.circ_groove_depth), "must be > 0 and leave the carcass (R - r_s - depth > R/10)");
    const double lean = g.circ_groove_depth * std::tan(g.draft_deg * std::numbers::pi / 180.0);
    const double pitch = crown / g.circ_grooves;
    if (!(g.circ_groove_width > 2.0 * lean + 1e-4 && g.circ_groove_width < pitch - 1e-4))
      raise_field("circ_groove_width", num(g.circ_groove_width),
                  fmt::format("must satisfy 2 depth tan(draft) = {:.4g} m < width < crown / count = {:.4g} m", 2.0 * lean, pitch));
  }
}

auto tire_of_tread(const std::string& tread, const TireGeometry& carcass) -> TireGeometry {
  if (tread != "slick" && tread != "treaded") raise_field("tread", tread, "must be slick or treaded");
  TireGeometry g = tread == "treaded" ? TireGeometry::treaded() : TireGeometry::slick();
  g.outer_radius = carcass.outer_radius;
  g.width = carcass.width;
  g.shoulder_radius = carcass.shoulder_radius;
  g.max_facet = carcass.max_facet;
  return g;
}

auto tire_json(const std::string& tread, const std::string& out, const TireGeometry& g, const TriangleMesh& m) -> std::string {
  json::Value j;
  j["tread"] = tread;
  j["out"] = out;
  j["triangles"] = m.triangles.size();
  j["vertices"] = m.vertices.size();
  j["volume_m3"] = mesh_volume(m);
  j["outer_radius_m"] = g.outer_radius;
  j["width_m"] = g.width;
  j["grooves"] = g.grooves;
  j["groove_depth_m"] = g.groove_depth;
  j["groove_width_m"] = g.groove_width;
  j["circ_grooves"] = g.circ_grooves;
  j["circ_groove_width_m"] = g.circ_groove_width;
  j["circ_groove_depth_m"] = g.circ_groove_depth;
  return json::dump(j, json::Digits::g10);
}

namespace {

// The angular columns: θ and the groove depth there (0 on a lug top or a slick).
struct Column {
  double theta;
  double depth;
};

auto columns(const TireGeometry& g) -> std::vector<Column> {
  const double R = g.outer_radius;
  std::vector<Column> c;
  auto span = [&](double t0, double t1, double d, double radius) {  // [t0, t1) in steps <= max_facet
    const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) * radius / g.max_facet)));
    for (int k = 0; k < n; ++k) c.push_back({t0 + (t1 - t0) * k / n, d});
  };
  if (g.grooves == 0) {
    span(0.0, 2.0 * std::numbers::pi, 0.0, R);
    return c;
  }
  const double pitch = 2.0 * std::numbers::pi / g.grooves;
  const double top = g.groove_width / R;                                                  // groove opening, rad
  const double lean = g.groove_depth * std::tan(g.draft_deg * std::numbers::pi / 180.0) / R;  // wall lean, rad
  for (int k = 0; k < g.grooves; ++k) {
    const double t = k * pitch;
    span(t, t + pitch - top, 0.0, R);                                       // lug top
    c.push_back({t + pitch - top, 0.0});                                    // groove edge (wall top)
    span(t + pitch - top + lean, t + pitch - lean, g.groove_depth, R - g.groove_depth);  // groove bottom
    c.push_back({t + pitch - lean, g.groove_depth});                        // wall foot
  }
  // the lug-top span starts each pitch at its edge; remove consecutive duplicates of θ
  std::vector<Column> out;
  for (const Column& col : c)
    if (out.empty() || col.theta > out.back().theta + 1e-12) out.push_back(col);
  return out;
}

// Across the width: (y, radius loss, circumferential groove depth) triples, the shoulders as
// quarter circles, the crown cut by the circumferential grooves.
struct ProfilePoint {
  double y;
  double loss;
  double depth;
};

auto profile(const TireGeometry& g) -> std::vector<ProfilePoint> {
  std::vector<ProfilePoint> p;
  const double h = 0.5 * g.width;
  const double rs = g.shoulder_radius;
  const int arc = rs > 0.0 ? std::max(3, static_cast<int>(std::ceil(0.5 * std::numbers::pi * rs / g.max_facet))) : 0;
  for (int k = 0; k < arc; ++k) {  // left shoulder: φ from 0 at the side (y = −h) to π/2 at the crown
    const double a = 0.5 * std::numbers::pi * static_cast<double>(k) / arc;
    p.push_back({-h + rs - rs * std::cos(a), rs - rs * std::sin(a), 0.0});
  }
  const double crown = 2.0 * (h - rs);
  const int n = std::max(1, static_cast<int>(std::ceil(crown / (3.0 * g.max_facet))));
  std::vector<ProfilePoint> c;
  for (int k = 0; k <= n; ++k) c.push_back({-(h - rs) + crown * k / n, 0.0, 0.0});
  if (g.circ_grooves > 0) {
    const double w = g.circ_groove_width, d = g.circ_groove_depth;
    const double lean = d * std::tan(g.draft_deg * std::numbers::pi / 180.0);
    std::vector<ProfilePoint> kept;
    for (const ProfilePoint& q : c) {  // drop the crown points inside a groove: the groove's own points replace them
      bool inside = false;
      for (int k = 0; k < g.circ_grooves; ++k) {
        const double yc = -(h - rs) + crown * (k + 0.5) / g.circ_grooves;
        inside = inside || std::abs(q.y - yc) <= 0.5 * w + 1e-9;
      }
      if (!inside) kept.push_back(q);
    }
    for (int k = 0; k < g.circ_grooves; ++k) {
      const double yc = -(h - rs) + crown * (k + 0.5) / g.circ_grooves;
      kept.push_back({yc - 0.5 * w, 0.0, 0.0});         // groove edge
      kept.push_back({yc - 0.5 * w + lean, 0.0, d});    // wall foot
      kept.push_back({yc + 0.5 * w - lean, 0.0, d});
      kept.push_back({yc + 0.5 * w, 0.0, 0.0});
    }
    std::sort(kept.begin(), kept.end(), [](const ProfilePoint& a, const ProfilePoint& b) { return a.y < b.y; });
    c = std::move(kept);
  }
  p.insert(p.end(), c.begin(), c.end());
  for (int k = arc - 1; k >= 0; --k) {  // right shoulder, mirrored
    const ProfilePoint q = p[static_cast<std::size_t>(k)];
    p.push_back({-q.y, q.loss, 0.0});
  }
  return p;
}

}  // namespace

auto mesh_volume(const TriangleMesh& m) -> double {
  double v = 0.0;
  for (const auto& t : m.triangles) v += dot(m.vertices[t[0]], cross(m.vertices[t[1]], m.vertices[t[2]]));
  return v / 6.0;
}

auto make_tire(const TireGeometry& g) -> TriangleMesh {
  validate(g);
  const std::vector<Column> cols = columns(g);
  const auto prof = profile(g);
  const auto nc = static_cast<std::uint32_t>(cols.size());
  const auto np = static_cast<std::uint32_t>(prof.size());
  TriangleMesh m;
  m.vertices.reserve(static_cast<std::size_t>(nc) * np + 2);
  for (const Column& c : cols)
    for (const ProfilePoint& q : prof) {
      const double rho = g.outer_radius - q.loss - std::max(c.depth, q.depth);
      m.vertices.push_back({rho * std::cos(c.theta), q.y, rho * std::sin(c.theta)});
    }
  const std::uint32_t left = nc * np;
  const std::uint32_t right = left + 1;
  m.vertices.push_back({0.0, prof.front().y, 0.0});
  m.vertices.push_back({0.0, prof.back().y, 0.0});
  auto v = [np](std::uint32_t c, std::uint32_t j) { return c * np + j; };
  for (std::uint32_t c = 0; c < nc; ++c) {
    const std::uint32_t d = (c + 1) % nc;
    for (std::uint32_t j = 0; j + 1 < np; ++j) {
      m.triangles.push_back({v(c, j), v(d, j), v(d, j + 1)});
      m.triangles.push_back({v(c, j), v(d, j + 1), v(c, j + 1)});
    }
    m.triangles.push_back({left, v(d, 0), v(c, 0)});
    m.triangles.push_back({right, v(c, np - 1), v(d, np - 1)});
  }
  if (mesh_volume(m) < 0.0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

}  // namespace terra::dem
