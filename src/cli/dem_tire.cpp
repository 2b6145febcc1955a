// terra dem tire: the 205/55 R16 tire meshes as STL.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "common/json.hpp"
#include "terra/core/error.hpp"
#include "terra/dem/mesh.hpp"
#include "terra/dem/tire.hpp"

namespace terra::cli {
namespace {

// --- tire ----------------------------------------------------------------------------------------

// The tread's fields as given: unset (NaN, -1) keeps the tread's own value (slick() or treaded()).
struct TreadOptions {
  int grooves = -1;
  double groove_depth = std::numeric_limits<double>::quiet_NaN();
  double groove_width = std::numeric_limits<double>::quiet_NaN();
  double draft_deg = std::numeric_limits<double>::quiet_NaN();
  int circ_grooves = -1;
  double circ_groove_width = std::numeric_limits<double>::quiet_NaN();
  double circ_groove_depth = std::numeric_limits<double>::quiet_NaN();
};

struct TireOptions {
  std::string tread = "slick";
  dem::TireGeometry g = dem::TireGeometry::slick();  // the carcass: radius, width, shoulder, facet
  TreadOptions t;
  std::string out = "tire.stl";
  bool json = false;
};

auto tire_geometry(const std::string& tread, const TreadOptions& t, const dem::TireGeometry& carcass) -> dem::TireGeometry {
  if (tread != "slick" && tread != "treaded") raise_field("--tread", tread, "must be slick or treaded");
  if (tread == "slick" && t.grooves > 0) raise_field("--grooves", fmt::format("{}", t.grooves), "needs --tread treaded");
  dem::TireGeometry g = tread == "treaded" ? dem::TireGeometry::treaded() : dem::TireGeometry::slick();
  g.outer_radius = carcass.outer_radius;
  g.width = carcass.width;
  g.shoulder_radius = carcass.shoulder_radius;
  g.max_facet = carcass.max_facet;
  auto set = [](double& field, double given) {
    if (!std::isnan(given)) field = given;
  };
  if (t.grooves >= 0) g.grooves = t.grooves;
  if (t.circ_grooves >= 0) g.circ_grooves = t.circ_grooves;
  set(g.groove_depth, t.groove_depth);
  set(g.groove_width, t.groove_width);
  set(g.draft_deg, t.draft_deg);
  set(g.circ_groove_width, t.circ_groove_width);
  set(g.circ_groove_depth, t.circ_groove_depth);
  dem::validate(g);
  return g;
}

void run_tire(const TireOptions& o) {
  const dem::TireGeometry g = tire_geometry(o.tread, o.t, o.g);
  const dem::TriangleMesh m = dem::make_tire(g);
  dem::write_stl(o.out, m, fmt::format("205/55 R16 {}", o.tread));
  const double v = dem::mesh_volume(m);
  if (o.json) {
    json::Value j;
    j["tread"] = o.tread;
    j["out"] = o.out;
    j["triangles"] = m.triangles.size();
    j["vertices"] = m.vertices.size();
    j["volume_m3"] = v;
    j["outer_radius_m"] = g.outer_radius;
    j["width_m"] = g.width;
    j["grooves"] = g.grooves;
    j["groove_depth_m"] = g.groove_depth;
    j["groove_width_m"] = g.groove_width;
    j["circ_grooves"] = g.circ_grooves;
    j["circ_groove_width_m"] = g.circ_groove_width;
    j["circ_groove_depth_m"] = g.circ_groove_depth;
    fmt::print("{}\n", dump(j));
  } else {
    fmt::print("205/55 R16 {}: {} triangles, {} vertices, volume {:.5f} m^3 -> {}\n", o.tread, m.triangles.size(),
               m.vertices.size(), v, o.out);
  }
}

}  // namespace

void setup_dem_tire(CLI::App& dem) {
  auto t = std::make_shared<TireOptions>();
  CLI::App* tc = dem.add_subcommand("tire", "Write the rigid 205/55 R16 tire (slick or treaded) as binary STL");
  tc->add_option("--tread", t->tread, "slick or treaded")->capture_default_str();
  // Defaults shown are treaded()'s (the calibrated P4x66); a slick has no grooves unless given.
  const dem::TireGeometry tg = dem::TireGeometry::treaded();
  tc->add_option("--grooves", t->t.grooves, fmt::format("Transverse (lateral) grooves around (treaded; default {})", tg.grooves));
  tc->add_option("--groove-depth", t->t.groove_depth, fmt::format("Groove depth, m (treaded default {})", tg.groove_depth));
  tc->add_option("--groove-width", t->t.groove_width, fmt::format("Groove width at the tread surface, m (treaded default {})", tg.groove_width));
  tc->add_option("--draft", t->t.draft_deg, fmt::format("Groove wall lean from the radial, degrees (default {})", tg.draft_deg));
  tc->add_option("--circ-grooves", t->t.circ_grooves,
                 fmt::format("Circumferential grooves across the crown (treaded default {}; 0: transverse grooves alone)", tg.circ_grooves));
  tc->add_option("--circ-groove-width", t->t.circ_groove_width,
                 fmt::format("Circumferential groove width at the surface, m (treaded default {})", tg.circ_groove_width));
  tc->add_option("--circ-groove-depth", t->t.circ_groove_depth,
                 fmt::format("Circumferential groove depth, m (treaded default {})", tg.circ_groove_depth));
  tc->add_option("--outer-radius", t->g.outer_radius, "Outer radius, m")->capture_default_str();
  tc->add_option("--width", t->g.width, "Width, m")->capture_default_str();
  tc->add_option("--shoulder-radius", t->g.shoulder_radius, "Shoulder rounding radius, m")->capture_default_str();
  tc->add_option("--facet", t->g.max_facet, "Largest facet edge along the tread, m")->capture_default_str();
  tc->add_option("--out", t->out, "The STL file")->capture_default_str();
  tc->add_flag("--json", t->json, "Print one JSON object");
  tc->callback([t] { run_tire(*t); });

}

}  // namespace terra::cli
