// terra dem tire: the 205/55 R16 tire meshes as STL (terra/dem/tire.hpp builds and checks them).
#include <fmt/format.h>

#include <memory>
#include <string>

#include "bin_options.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "setting_options.hpp"
#include "terra/core/error.hpp"
#include "terra/dem/mesh.hpp"
#include "terra/dem/tire.hpp"

namespace terra::cli {
namespace {

struct TireOptions {
  std::string tread = "slick";
  std::shared_ptr<SettingOptions<dem::TireGeometry>> set;  // the numbers given (the others: the tread's own)
  int grooves = -1;       // -1: the tread's own
  int circ_grooves = -1;
  std::string out = "tire.stl";
  bool json = false;
};

void run_tire(const TireOptions& o) {
  dem::TireGeometry g = dem::tire_of_tread(o.tread, dem::TireGeometry::slick());
  if (o.tread == "slick" && o.grooves > 0) raise_field("--grooves", fmt::format("{}", o.grooves), "needs --tread treaded");
  o.set->apply(g);
  if (o.grooves >= 0) g.grooves = o.grooves;
  if (o.circ_grooves >= 0) g.circ_grooves = o.circ_grooves;
  dem::validate(g);
  const dem::TriangleMesh m = dem::make_tire(g);
  dem::write_stl(o.out, m, fmt::format("205/55 R16 {}", o.tread));
  if (o.json) fmt::print("{}\n", dem::tire_json(o.tread, o.out, g, m));
  else
    fmt::print("205/55 R16 {}: {} triangles, {} vertices, volume {:.5f} m^3 -> {}\n", o.tread, m.triangles.size(), m.vertices.size(),
               dem::mesh_volume(m), o.out);
}

}  // namespace

void setup_dem_tire(CLI::App& dem) {
  auto t = std::make_shared<TireOptions>();
  CLI::App* tc = dem.add_subcommand("tire", "Write the rigid 205/55 R16 tire (slick or treaded) as binary STL");
  tc->add_option("--tread", t->tread, "slick or treaded")->capture_default_str();
  // Defaults shown are treaded()'s (the calibrated P4x66); a slick has no grooves unless given.
  const dem::TireGeometry tg = dem::TireGeometry::treaded();
  t->set = std::make_shared<SettingOptions<dem::TireGeometry>>(*tc, dem::TireGeometry::slick());
  auto& s = *t->set;
  tc->add_option("--grooves", t->grooves, fmt::format("Transverse (lateral) grooves around (treaded; default {})", tg.grooves));
  s.add("groove_depth", fmt::format("Groove depth, m (treaded default {})", tg.groove_depth), {}, false);
  s.add("groove_width", fmt::format("Groove width at the tread surface, m (treaded default {})", tg.groove_width), {}, false);
  s.add("draft_deg", fmt::format("Groove wall lean from the radial, degrees (default {})", tg.draft_deg), "--draft", false);
  tc->add_option("--circ-grooves", t->circ_grooves,
                 fmt::format("Circumferential grooves across the crown (treaded default {}; 0: transverse grooves alone)", tg.circ_grooves));
  s.add("circ_groove_width", fmt::format("Circumferential groove width at the surface, m (treaded default {})", tg.circ_groove_width), {},
        false);
  s.add("circ_groove_depth", fmt::format("Circumferential groove depth, m (treaded default {})", tg.circ_groove_depth), {}, false);
  s.add("outer_radius", "Outer radius, m");
  s.add("width", "Width, m");
  s.add("shoulder_radius", "Shoulder rounding radius, m");
  s.add("max_facet", "Largest facet edge along the tread, m", "--facet");
  tc->add_option("--out", t->out, "The STL file")->capture_default_str();
  tc->add_flag("--json", t->json, "Print one JSON object");
  FlagNames f = s.flags();
  f.emplace_back("tread", "--tread");
  f.emplace_back("grooves", "--grooves");
  f.emplace_back("circ_grooves", "--circ-grooves");
  tc->callback(naming_flags(f, [t] { run_tire(*t); }));
}

}  // namespace terra::cli
