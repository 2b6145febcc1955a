// terra::dem rigid tires as triangle meshes: a generator for the seed's 205/55 R16 (outer radius
// 0.316 m, width 0.205 m, rounded shoulders), slick or with transverse grooves (count, depth,
// width and the walls' draft as parameters). The mesh is closed and wound outward (one-sided), its
// axle along y through the origin; write it with write_stl, or use any STL tire instead.
//
// Construction: the tread is a surface over (θ, y). Across the width the profile is flat over
// the crown and a quarter circle of radius shoulder_radius at each shoulder (ρ(±w/2) = R − r_s);
// around, a slick has `segments` equal columns; a treaded tire repeats per pitch 2π/grooves a
// lug top (radius R) and a groove bottom (R − depth) of width groove_width at the top, joined by
// walls leaning by `draft` (real groove walls do; it also keeps every facet non-degenerate). The
// two sides are flat discs (fans to the axle point). Circumferential grooves cut the crown's
// profile across the width the same way; the tread is the radial height field R − loss(y) −
// max(transverse depth(θ), circumferential depth(y)), so the mesh stays closed.
#pragma once

#include <array>
#include <string>

#include <string>

#include "terra/dem/fields.hpp"
#include "terra/dem/mesh.hpp"

namespace terra::dem {

struct TireGeometry {
  double outer_radius = 0.316;    ///< R, m (205/55 R16: 0.2032 m rim + 0.55 × 0.205 m sidewall)
  double width = 0.205;           ///< m
  double shoulder_radius = 0.025;  ///< m (< width / 2)
  int grooves = 0;                ///< transverse grooves around (0: slick)
  double groove_depth = 0.008;    ///< m (the model file's lug height b_L)
  double groove_width = 0.0165;   ///< at the tread surface, m (half the pitch of 60 grooves; treaded(): 6 mm)
  double draft_deg = 10.0;        ///< lean of the groove walls from the radial, degrees
  double max_facet = 0.006;       ///< the largest facet edge along the tread, m
  // Circumferential grooves (a passenger-tire pattern with the transverse ones): count, evenly
  // spaced across the crown (centres at (k + ½)/count of it), width at the surface, depth; their
  // walls lean by the same draft. Where they cross a transverse groove the deeper one holds.
  int circ_grooves = 0;
  double circ_groove_width = 0.010;  ///< m
  double circ_groove_depth = 0.008;  ///< m
  /// The seed's slick 205/55 R16; treaded(): the passenger pattern P4x66 chosen by the soil-bin
  /// calibration (validation/dem/bin, §6): 4 circumferential grooves 10 mm wide and 66 lateral
  /// grooves 6 mm wide (pitch 30 mm), all 8 mm deep. The seed gives no tread dimensions.
  static auto slick() -> TireGeometry;
  static auto treaded() -> TireGeometry;
};

/// The tire's numbers and their own rules (fields.hpp); validate() adds the rules that read other
/// fields (the shoulder against the width, the grooves against the pitch and the carcass).
template <>
struct SettingTable<TireGeometry> {
  using S = TireGeometry;
  static constexpr std::array rows{
      Setting<S>{"outer_radius", &S::outer_radius, rule::above(0.0, "must be > 0 (m)")},
      Setting<S>{"width", &S::width, rule::above(0.0, "must be > 0 (m)")},
      Setting<S>{"shoulder_radius", &S::shoulder_radius, rule::in_code("must satisfy 0 <= r_s < width / 2 and < outer radius / 2")},
      Setting<S>{"groove_depth", &S::groove_depth, rule::in_code("must be > 0 and leave the carcass (R - r_s - depth > R/10)")},
      Setting<S>{"groove_width", &S::groove_width, rule::in_code("must satisfy 2 depth tan(draft) < width < pitch")},
      Setting<S>{"draft_deg", &S::draft_deg, rule::range(0.0, false, 45.0, true, "must satisfy 0 <= draft < 45 deg")},
      Setting<S>{"max_facet", &S::max_facet, rule::in_code("must satisfy 0 < facet <= R / 10")},
      Setting<S>{"circ_groove_width", &S::circ_groove_width, rule::in_code("must satisfy 2 depth tan(draft) < width < crown / count")},
      Setting<S>{"circ_groove_depth", &S::circ_groove_depth, rule::in_code("must be > 0 and leave the carcass (R - r_s - depth > R/10)")},
  };
};

/// The tire of a tread (slick or treaded) with the carcass of `carcass` (radius, width, shoulder,
/// facet). Throws bad_input naming `tread`.
auto tire_of_tread(const std::string& tread, const TireGeometry& carcass) -> TireGeometry;
/// The JSON object of `terra dem tire --json`: the mesh's counts and volume and the geometry.
auto tire_json(const std::string& tread, const std::string& out, const TireGeometry& g, const TriangleMesh& m) -> std::string;

/// Check the geometry; throws terra::error(bad_input) naming the first bad field.
void validate(const TireGeometry& g);
/// The closed, outward-wound mesh of the tire (axle along y through the origin), m.
auto make_tire(const TireGeometry& g) -> TriangleMesh;
/// The enclosed volume of a closed mesh (the divergence theorem; > 0 when wound outward), m³.
auto mesh_volume(const TriangleMesh& m) -> double;

}  // namespace terra::dem
